"""ctamp: the geometric reasoner of combined task and motion planning, from Python.

Load a robot once, then check or instantiate symbolic action sequences::

    import ctamp
    robot = ctamp.Robot()                          # the shipped robot and its maps
    scene = ctamp.Scene.load("stacking")
    seq = ctamp.Sequence.load("stacking", scene)
    ctamp.filter(robot, scene, seq).consistent     # Alg. 3: is it geometrically consistent?
    r = ctamp.solve(robot, scene, seq, algorithm="saf", seed=0)
    r.outcome, r.steps[0].q, r.steps[0].path       # numpy arrays
    p = ctamp.plan(robot, "regrasp_reachable")     # the task-planning loop, from a goal
    p.plan, p.steps[0].q                           # the plan; its solution's numpy arrays

Results carry the fields of ``ctamp filter --json`` / ``ctamp solve --json`` / ``ctamp plan
--json`` (docs/formats/results.md, docs/cli/plan.md); ``to_dict()`` returns that document. Bad
input raises ``ctamp.InputError`` (a ``ValueError``) with ``file``, ``line`` and ``field``.
``filter``, ``solve`` and ``plan`` release the GIL, so threads run them in parallel. See
docs/python.md.
"""

import copy
import json

from . import _ctamp
from ._ctamp import InputError, Robot, Scene, Sequence, StopFlag

__all__ = [
    "InputError",
    "Robot",
    "Scene",
    "Sequence",
    "StopFlag",
    "FilterResult",
    "SolveResult",
    "PlanResult",
    "Step",
    "filter",
    "solve",
    "plan",
    "robot_info",
]


def _scene_from_dict(scene, objects=(), file="<scene_dict>"):
    """A scene from a dict with the keys of the YAML format (JSON is YAML; error lines refer
    to the dict dumped with one key per line)."""
    return Scene.from_yaml(json.dumps(scene, indent=1), list(objects), file)


def _sequence_from_actions(actions, scene, file="<actions>"):
    """A sequence from a list of action lines ("pick left_hand top Oz1 cup1", ...)."""
    return Sequence.from_text("\n".join(actions) + "\n", scene, file)


Scene.from_dict = staticmethod(_scene_from_dict)
Sequence.from_actions = staticmethod(_sequence_from_actions)


class _Document:
    """A result document whose keys read as attributes."""

    def __init__(self, document):
        self._document = document

    def __getattr__(self, name):
        try:
            return self.__dict__["_document"][name]
        except KeyError:
            raise AttributeError(name) from None

    def __dir__(self):
        return sorted(set(super().__dir__()) | set(self._document))

    def to_dict(self):
        """The document, as ``--json`` prints it and the service answers it."""
        return copy.deepcopy(self._document)

    def __repr__(self):
        keys = ("outcome", "consistent", "configs", "length", "culprit_action", "time_s")
        shown = ", ".join(f"{k}={self._document[k]!r}" for k in keys if k in self._document)
        return f"{type(self).__name__}({shown})"


class FilterResult(_Document):
    """The result of ``filter`` (format "ctamp-filter-result"): ``consistent``, the culprit
    (``culprit_action``, ``culprit_line``, ``culprit_text``), counts, ``*_time_s``, and
    ``intervals`` (variable name to [lo, hi])."""


class Step:
    """One instantiated action of a solution: ``action`` (1-based), ``text``, ``arm``,
    ``instance``, ``sampled``, ``tcp`` (pose dict), ``q`` (numpy, one angle per joint) and
    ``path`` (numpy, one row per configuration from the previous one to ``q``)."""

    def __init__(self, step):
        import numpy as np  # only results with configurations need numpy

        self._step = step
        self.action = step["action"]
        self.text = step["text"]
        self.kind = step["kind"]
        self.arm = step["arm"]
        self.instance = step["instance"]
        self.sampled = list(step["sampled"])
        self.tcp = step["tcp"]
        self.q = np.asarray(step["q"], dtype=float)
        self.path = np.asarray(step["path"], dtype=float).reshape(-1, len(step["q"]))

    def to_dict(self):
        """The step as the solution document holds it (docs/formats/solution.md)."""
        return copy.deepcopy(self._step)

    def __repr__(self):
        return f"Step({self.action}: {self.text!r}, {len(self.path)} path points)"


class _SolvedDocument(_Document):
    """A result document with a solution document and its steps (``solve``, ``plan``)."""

    def __init__(self, document, solution):
        super().__init__(document)
        self.__dict__["solution"] = solution
        self.__dict__["steps"] = [Step(s) for s in solution.get("steps", [])]

    @property
    def solved(self):
        """True when the outcome is "solved": every action instantiated (for ``plan``, a plan
        found and, with a scene, instantiated)."""
        return self._document["outcome"] == "solved"


class SolveResult(_SolvedDocument):
    """The result of ``solve`` (format "ctamp-solve-result"): ``outcome`` ("solved",
    "rejected", "cutoff", "timeout", "interrupted"), counts, the culprit, ``*_time_s``;
    ``solution`` is the solution document (docs/formats/solution.md) and ``steps`` its
    steps with numpy arrays (empty unless solved)."""


class PlanResult(_SolvedDocument):
    """The result of ``plan`` (format "ctamp-plan-result"): ``outcome`` ("solved",
    "infeasible", "undecided", "timeout", "interrupted"), ``message``, ``plan`` (the actions in
    plan-file form, "(pick left_hand top oz1 cup1 table)"), ``length``, ``bound``,
    ``searched_length``, the planner's counts, ``*_time_s`` and ``layers``; ``solution`` is the
    solution document of the plan's geometric actions (docs/formats/solution.md) and ``steps``
    its steps with numpy arrays (empty unless solved with a scene)."""


def filter(robot, scene, sequence):  # noqa: A001 (the command's name)
    """Builds the sequence's constraint network and filters its domains (Alg. 3), as
    ``ctamp filter``. Returns a FilterResult. Raises InputError for bad input."""
    return FilterResult(json.loads(_ctamp.filter_json(robot, scene, sequence)))


def solve(robot, scene, sequence, *, stop=None, **options):
    """Instantiates the sequence with SAF or DFS, as ``ctamp solve``. ``options`` are solve's
    command-line options without dashes (algorithm="dfs", seed=3, max_configs=500,
    time_limit=5.0, no_smooth=True, ...); ``stop``, a StopFlag, stops it from another thread
    (outcome "interrupted"). Returns a SolveResult. Raises InputError for bad input and
    TypeError for an unknown option."""
    unknown = sorted(set(options) - set(_ctamp.solve_option_names()))
    if unknown:
        raise TypeError(f"solve() got unknown options {unknown}; known: "
                        f"{sorted(_ctamp.solve_option_names())}")
    report, solution = _ctamp.solve_json(robot, scene, sequence, json.dumps(options), stop)
    return SolveResult(json.loads(report), json.loads(solution))


def plan(robot, scene=None, goal=None, *, domain=None, problem=None, domain_text=None,
         problem_text=None, objects=(), stop=None, **options):
    """Plans from a goal with the geometric reasoner in the loop, as ``ctamp plan``.

    ``scene``: a path or the name of a shipped problem or scene (data/problems/ first), a dict
    with the YAML's keys (a ``goal`` key among them), or a ``Scene`` (with its overrides; its
    goal section is read from its file or YAML); ``objects`` are NAME=x,y,z,yaw overrides of a
    scene named by a string or a dict. ``goal``: a goal file or shipped problem name, a list of
    goal atoms (``[{"object": "cup1", "on": "tray"}]``) or a dict with the key ``goal``;
    default: the scene's ``goal:`` section. ``domain`` and ``problem`` (paths) or
    ``domain_text`` and ``problem_text`` (PDDL text) plan from PDDL instead, checked against
    ``scene`` when one is given, purely symbolically otherwise. ``options`` are plan's
    command-line options without dashes (max_length=6, algorithm="dfs", time_limit=30.0,
    plan_time_limit=3.0, no_prefix_filter=True, seed=2, ...); ``stop``, a StopFlag, stops it
    from another thread (outcome "interrupted"). Returns a PlanResult. Raises InputError for
    bad input and TypeError for an unknown option."""
    unknown = sorted(set(options) - set(_ctamp.plan_option_names()))
    if unknown:
        raise TypeError(f"plan() got unknown options {unknown}; known: "
                        f"{sorted(_ctamp.plan_option_names())}")
    params = dict(options)
    scene_object = None
    if isinstance(scene, Scene):
        if objects:
            raise TypeError("plan(): objects go with a scene name or dict; a Scene has its own")
        scene_object = scene
    elif isinstance(scene, dict):
        params["scene_yaml"] = json.dumps(scene, indent=1)
    elif scene is not None:
        params["scene"] = str(scene)
    if objects:
        params["object"] = list(objects)
    if isinstance(goal, (list, tuple)):
        params["goal_yaml"] = json.dumps({"goal": list(goal)}, indent=1)
    elif isinstance(goal, dict):
        params["goal_yaml"] = json.dumps(goal, indent=1)
    elif goal is not None:
        params["goal"] = str(goal)
    for key, value in (("domain", domain), ("problem", problem), ("domain_text", domain_text),
                       ("problem_text", problem_text)):
        if value is not None:
            params[key] = str(value)
    report, solution = _ctamp.plan_json(robot, scene_object, json.dumps(params), stop)
    return PlanResult(json.loads(report), json.loads(solution))


def robot_info(robot):
    """``ctamp robot info --json`` for the loaded robot, as a dict."""
    return json.loads(robot.info_json())
