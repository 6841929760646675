"""ctamp.filter: results equal `ctamp filter --json` for the same inputs."""

import ctamp
from conftest import strip_times


def test_a_consistent_sequence_has_the_fields_of_the_json(robot, cli):
    scene = ctamp.Scene.load("pick_place")
    sequence = ctamp.Sequence.load("pick_place", scene)
    result = ctamp.filter(robot, scene, sequence)
    assert result.consistent is True
    assert result.culprit_action is None
    assert result.format == "ctamp-filter-result"
    assert result.intervals["cup1.x@0"] == [0.58, 0.58]
    code, expected = cli("filter", "--scene", "pick_place", "--sequence", "pick_place")
    assert code == 0
    assert strip_times(result.to_dict()) == strip_times(expected)


def test_an_unreachable_object_names_the_culprit_like_the_command(robot, cli):
    override = "cup2=1.10,-0.7,0.80,0"
    scene = ctamp.Scene.load("pick_place", objects=[override])
    assert scene.objects == [override]
    result = ctamp.filter(robot, scene, ctamp.Sequence.load("pick_place", scene))
    assert result.consistent is False
    assert (result.culprit_action, result.culprit_line) == (3, 5)
    code, expected = cli("filter", "--scene", "pick_place", "--sequence", "pick_place",
                         "--object", override)
    assert code == 1
    assert strip_times(result.to_dict()) == strip_times(expected)


def test_scenes_and_sequences_from_text_dicts_and_action_lists(robot):
    with open("data/scenes/pick_place.yaml", encoding="utf-8") as f:
        yaml_text = f.read()
    scene = ctamp.Scene.from_yaml(yaml_text)
    assert scene.name == "pick_place"
    assert "cup1" in scene.object_names
    actions = ["pick left_hand top Oz1 cup1", "place left_hand top rack Oz1 cup1"]
    sequence = ctamp.Sequence.from_actions(actions, scene)
    assert sequence.actions == actions
    assert ctamp.filter(robot, scene, sequence).consistent
    # The same scene from a dict (what json.loads of the YAML's JSON form gives).
    as_dict = {
        "name": "one_cup",
        "bodies": {"table": {"size": [0.7, 1.6, 0.05], "position": [0.8, 0.0, 0.775]}},
        "locations": {"table": {"body": "table", "position": [0.8, 0.0], "size": [0.62, 1.52]}},
        "objects": {"cup1": {"kind": "cup", "radius": 0.04, "height": 0.09,
                             "grasps": {"top": {"delta": 0.08, "epsilon": 0.01}},
                             "location": "table", "orientation": "Oz1",
                             "pose": {"x": 0.58, "y": 0.12, "yaw_deg": 0}}},
    }
    one_cup = ctamp.Scene.from_dict(as_dict)
    assert one_cup.name == "one_cup"
    text = "pick left_hand top Oz1 cup1\nplace left_hand top table Oz1 cup1\n"
    assert ctamp.filter(robot, one_cup, ctamp.Sequence.from_text(text, one_cup)).consistent
