"""ctamp.plan: the task-planning loop from Python, equal to `ctamp plan --json`, with the
solution's numpy configurations; inline scenes and goals; PDDL; errors; stopping."""

import os
import threading
import time

import numpy as np
import pytest

import ctamp
from conftest import strip_times

PDDL = os.path.join(os.path.dirname(__file__), "..", "..", "tests", "data", "pddl")
PROBLEMS = os.path.join(os.path.dirname(__file__), "..", "..", "data", "problems")


def plan(*args, **kwargs):
    """ctamp.plan without time budgets per search (plan_budget=0), so that which plan comes
    first does not depend on the machine's speed."""
    return ctamp.plan(*args, plan_budget=0, **kwargs)


def cli_plan(cli, *args):
    """`ctamp plan ARGS --plan-budget 0`."""
    return cli("plan", *args, "--plan-budget", "0")


def test_a_shipped_problem_is_planned_as_the_command_plans_it(robot, cli):
    result = plan(robot, "regrasp_reachable")
    assert result.solved
    assert result.format == "ctamp-plan-result"
    assert result.length == 2 and len(result.plan) == 2
    assert len(result.steps) == 2
    joints = len(result.solution["joint_names"][result.steps[0].arm])
    for step in result.steps:
        assert isinstance(step.q, np.ndarray) and step.q.shape == (joints,)
        np.testing.assert_allclose(step.path[-1], step.q)
    code, expected = cli_plan(cli, "--scene", "regrasp_reachable")
    assert code == 0
    assert strip_times(result.to_dict()) == strip_times(expected)


def test_an_infeasible_goal_is_an_outcome_with_the_commands_fields(robot, cli):
    result = plan(robot, "unreachable", max_length=3)
    assert result.outcome == "infeasible" and not result.solved
    assert result.steps == [] and result.solution == {}
    code, expected = cli_plan(cli, "--scene", "unreachable", "--max-length", "3")
    assert code == 1
    assert strip_times(result.to_dict()) == strip_times(expected)


def test_object_overrides_apply_to_the_planned_scene(robot, cli):
    # regrasp_reachable's cup1 moved out of reach: infeasible, where the shipped one is solved.
    far = "cup1=1.10,-0.70,0.89,0"
    result = plan(robot, "regrasp_reachable", objects=[far], max_length=3)
    assert result.outcome == "infeasible"
    code, expected = cli_plan(cli, "--scene", "regrasp_reachable", "--object", far,
                         "--max-length", "3")
    assert code == 1
    assert strip_times(result.to_dict()) == strip_times(expected)
    scene = ctamp.Scene.load(os.path.join(PROBLEMS, "regrasp_reachable.yaml"), objects=[far])
    assert strip_times(plan(robot, scene, max_length=3).to_dict()) == strip_times(expected)
    with pytest.raises(TypeError):
        plan(robot, scene, objects=[far])


GOAL = [{"object": "cup1", "on": "tray", "orientation": "Oz2"}]  # regrasp_reachable's


def test_scenes_and_goals_given_inline_plan_as_the_files(robot):
    file = os.path.join(PROBLEMS, "regrasp_reachable.yaml")
    with open(file, encoding="utf-8") as f:
        text = f.read()
    scene_text = text[:text.index("\ngoal:")] + "\n"
    named = strip_times(plan(robot, "regrasp_reachable").to_dict())
    # A Scene made from the problem's text or loaded from its file carries its goal section.
    assert strip_times(plan(robot, ctamp.Scene.from_yaml(text)).to_dict()) == named
    assert strip_times(plan(robot, ctamp.Scene.load(file)).to_dict()) == named
    # The goal as a list, or as a dict with the key goal.
    scene = ctamp.Scene.from_yaml(scene_text)
    assert strip_times(plan(robot, scene, goal=GOAL).to_dict()) == named
    assert strip_times(plan(robot, scene, goal={"goal": GOAL}).to_dict()) == named
    with pytest.raises(ctamp.InputError) as e:
        plan(robot, scene)
    assert e.value.field == "goal"


def test_a_scene_dict_plans_as_its_file(robot):
    yaml = pytest.importorskip("yaml")
    with open(os.path.join(PROBLEMS, "regrasp_reachable.yaml"), encoding="utf-8") as f:
        text = f.read()
    document = yaml.safe_load(text[:text.index("\ngoal:")])
    named = strip_times(plan(robot, "regrasp_reachable").to_dict())
    assert strip_times(plan(robot, {**document, "goal": GOAL}).to_dict()) == named
    assert strip_times(plan(robot, document, goal=GOAL).to_dict()) == named


def test_a_pddl_problem_without_a_scene_is_planned_symbolically(robot, cli):
    domain = os.path.join(PDDL, "blocksworld_domain.pddl")
    problem = os.path.join(PDDL, "blocksworld_sussman.pddl")
    result = plan(robot, domain=domain, problem=problem)
    assert result.solved and result.length == 6 and result.plans_searched == 0
    assert result.steps == []
    with open(domain, encoding="utf-8") as f:
        domain_text = f.read()
    with open(problem, encoding="utf-8") as f:
        problem_text = f.read()
    inline = plan(robot, domain_text=domain_text, problem_text=problem_text)
    assert inline.plan == result.plan
    code, expected = cli_plan(cli, "--domain", domain, "--problem", problem)
    assert code == 0
    assert strip_times(result.to_dict()) == strip_times(expected)


def test_bad_input_raises_input_error_with_file_line_and_field(robot):
    with pytest.raises(ctamp.InputError) as e:
        plan(robot, "regrasp", goal=[{"object": "cup1", "on": "tray"},
                                           {"object": "cup7", "on": "tray"}])
    assert isinstance(e.value, ValueError)
    assert (e.value.file, e.value.field) == ("<goal_yaml>", "goal[1].object")
    assert e.value.line > 0
    with pytest.raises(ctamp.InputError) as e:
        plan(robot, "regrasp")
    assert e.value.field == "goal" and e.value.file.endswith("regrasp.yaml")
    with pytest.raises(ctamp.InputError) as e:
        plan(robot, domain=os.path.join(PDDL, "blocksworld_domain.pddl"))
    assert e.value.field == "problem"
    with pytest.raises(TypeError):
        plan(robot, "regrasp_reachable", max_lenght=3)


def test_another_thread_stops_a_running_plan(robot):
    # DFS on the unreachable cup searches every candidate plan up to the bound: far longer
    # than the wait below. With the GIL held by the plan, this thread could not set the flag.
    stop = ctamp.StopFlag()
    results = []
    worker = threading.Thread(target=lambda: results.append(
        plan(robot, "unreachable", algorithm="dfs", max_length=40, stop=stop)))
    worker.start()
    time.sleep(0.5)
    stop.set()
    worker.join()
    assert results[0].outcome == "interrupted"
