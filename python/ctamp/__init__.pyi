"""Type hints of the ctamp package (docs/python.md)."""

from typing import Any, Dict, List, Optional, Sequence as _Seq, Union

import numpy

from ._ctamp import InputError as InputError
from ._ctamp import Robot as Robot
from ._ctamp import Scene as Scene
from ._ctamp import Sequence as Sequence
from ._ctamp import StopFlag as StopFlag

class FilterResult:
    """``ctamp filter --json``'s document as attributes (docs/formats/results.md)."""

    format: str
    version: int
    scene: str
    sequence: str
    outcome: str
    consistent: bool
    message: str
    num_actions: int
    num_variables: int
    num_constraints: int
    lp_solves: int
    domains_created: int
    domains_kept: int
    culprit_action: Optional[int]
    culprit_line: Optional[int]
    culprit_text: Optional[str]
    culprit_finals: bool
    culprit_final_lines: List[int]
    time_s: float
    intervals: Dict[str, List[float]]
    def __getattr__(self, name: str) -> Any: ...
    def to_dict(self) -> Dict[str, Any]: ...

class Step:
    """One instantiated action of a solution."""

    action: int
    text: str
    kind: str
    arm: str
    instance: int
    sampled: List[float]
    tcp: Dict[str, List[float]]
    q: numpy.ndarray
    path: numpy.ndarray
    def to_dict(self) -> Dict[str, Any]: ...

class _SolvedDocument:
    """A result document as attributes, with the solution and its steps."""

    solution: Dict[str, Any]
    steps: List[Step]
    @property
    def solved(self) -> bool: ...
    def __getattr__(self, name: str) -> Any: ...
    def to_dict(self) -> Dict[str, Any]: ...

class SolveResult(_SolvedDocument):
    """``ctamp solve --json``'s document as attributes, with the solution and its steps."""

    format: str
    version: int
    outcome: str
    algorithm: str
    seed: int
    message: str
    configs: int
    samples: int
    culprit_action: Optional[int]
    time_s: float

class PlanResult(_SolvedDocument):
    """``ctamp plan --json``'s document as attributes, with the solution and its steps."""

    format: str
    version: int
    outcome: str
    message: str
    bound: int
    searched_length: int
    plan: List[str]
    length: int
    nodes_expanded: int
    nodes_generated: int
    prefixes_checked: int
    prefixes_filtered: int
    prefixes_pruned: int
    candidates: int
    plans_searched: int
    plans_rejected: int
    plans_undecided: int
    plans_deferred: int
    time_s: float
    cpu_time_s: float
    layers: List[Dict[str, Any]]

def filter(robot: Robot, scene: Scene, sequence: Sequence) -> FilterResult: ...
def solve(
    robot: Robot, scene: Scene, sequence: Sequence, *, stop: Optional[StopFlag] = None, **options: Any
) -> SolveResult: ...
def plan(
    robot: Robot,
    scene: Union[str, Dict[str, Any], Scene, None] = None,
    goal: Union[str, List[Dict[str, Any]], Dict[str, Any], None] = None,
    *,
    domain: Optional[str] = None,
    problem: Optional[str] = None,
    domain_text: Optional[str] = None,
    problem_text: Optional[str] = None,
    objects: _Seq[str] = ...,
    stop: Optional[StopFlag] = None,
    **options: Any,
) -> PlanResult: ...
def robot_info(robot: Robot) -> Dict[str, Any]: ...
