"""ctamp.InputError: a ValueError with the file, line and field of the bad input."""

import pytest

import ctamp


def test_input_error_is_a_value_error():
    assert issubclass(ctamp.InputError, ValueError)


def test_a_bad_sequence_line_names_its_file_line_and_field():
    scene = ctamp.Scene.load("pick_place")
    with pytest.raises(ctamp.InputError) as info:
        ctamp.Sequence.from_text("pick left_hand top Oz1 cup1\npick left_hand top Oz1 cup9\n",
                                 scene, file="plan.txt")
    error = info.value
    assert error.file == "plan.txt"
    assert error.line == 2
    assert error.field != ""
    assert "cup9" in str(error)


def test_a_bad_scene_yaml_names_the_line():
    with pytest.raises(ctamp.InputError) as info:
        ctamp.Scene.from_yaml("name: x\nbodies:\n  table: {size: [1, 2]}\n", file="s.yaml")
    assert info.value.file == "s.yaml"
    assert info.value.line >= 1


def test_a_missing_scene_file_and_a_bad_override():
    with pytest.raises(ctamp.InputError) as info:
        ctamp.Scene.load("no_such_scene")
    assert "no_such_scene" in info.value.file
    with pytest.raises(ctamp.InputError) as info:
        ctamp.Scene.load("pick_place", objects=["cup7=1,2,3,0"])
    assert info.value.field != ""


def test_bad_solve_options(robot):
    scene = ctamp.Scene.load("pick_place")
    sequence = ctamp.Sequence.load("pick_place", scene)
    with pytest.raises(TypeError):
        ctamp.solve(robot, scene, sequence, max_config=3)
    with pytest.raises(ctamp.InputError) as info:
        ctamp.solve(robot, scene, sequence, algorithm="bfs")
    assert info.value.field == "algorithm"
    with pytest.raises(ctamp.InputError) as info:
        ctamp.solve(robot, scene, sequence, seed=-1)
    assert info.value.field == "seed"


def test_a_sequence_must_be_used_with_its_scene(robot):
    a = ctamp.Scene.load("pick_place")
    b = ctamp.Scene.load("pick_place")
    with pytest.raises(ctamp.InputError):
        ctamp.filter(robot, b, ctamp.Sequence.load("pick_place", a))
