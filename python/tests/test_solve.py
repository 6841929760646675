"""ctamp.solve: results with numpy configurations and paths, equal to `ctamp solve --json`."""

import numpy as np

import ctamp
from conftest import strip_times


def test_a_solved_sequence_has_numpy_steps_and_the_commands_fields(robot, cli):
    scene = ctamp.Scene.load("pick_place")
    sequence = ctamp.Sequence.load("pick_place", scene)
    result = ctamp.solve(robot, scene, sequence, algorithm="saf", seed=3)
    assert result.solved
    assert result.format == "ctamp-solve-result"
    assert len(result.steps) == len(sequence.actions)
    joints = len(result.solution["joint_names"][result.steps[0].arm])
    for step in result.steps:
        assert isinstance(step.q, np.ndarray) and step.q.shape == (joints,)
        assert step.path.ndim == 2 and step.path.shape[1] == joints
        # A path ends at its step's configuration.
        np.testing.assert_allclose(step.path[-1], step.q)
    code, expected = cli("solve", "--scene", "pick_place", "--sequence", "pick_place",
                         "--algorithm", "saf", "--seed", "3")
    assert code == 0
    assert strip_times(result.to_dict()) == strip_times(expected)


def test_dfs_with_a_cutoff_is_an_outcome_not_an_error(robot, cli):
    scene = ctamp.Scene.load("stacking")
    sequence = ctamp.Sequence.load("stacking", scene)
    result = ctamp.solve(robot, scene, sequence, algorithm="dfs", max_configs=2, no_smooth=True)
    assert result.outcome == "cutoff"
    assert result.steps == []
    code, expected = cli("solve", "--scene", "stacking", "--sequence", "stacking",
                         "--algorithm", "dfs", "--max-configs", "2", "--no-smooth")
    assert code == 1
    assert strip_times(result.to_dict()) == strip_times(expected)
