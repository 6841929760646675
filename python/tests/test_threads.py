"""The GIL is released while solving: another Python thread runs meanwhile (and can stop
the solve through a StopFlag); filters in several threads give the same answers."""

import threading
import time
from concurrent.futures import ThreadPoolExecutor

import ctamp
from conftest import strip_times


def test_another_thread_stops_a_running_solve(robot):
    # Cup2 out of reach: DFS searches until its cutoff, far longer than the wait below.
    scene = ctamp.Scene.load("pick_place", objects=["cup2=1.10,-0.7,0.80,0"])
    sequence = ctamp.Sequence.load("pick_place", scene)
    stop = ctamp.StopFlag()
    results = []
    worker = threading.Thread(target=lambda: results.append(
        ctamp.solve(robot, scene, sequence, algorithm="dfs", max_configs=1000000, stop=stop)))
    worker.start()
    # With the GIL held by the solve, this thread could not run until the solve ended by
    # its cutoff, and the outcome would be "cutoff" or "rejected".
    time.sleep(0.5)
    stop.set()
    worker.join()
    assert results[0].outcome == "interrupted"


def test_filters_in_threads_equal_filters_in_sequence(robot):
    scene = ctamp.Scene.load("stacking")
    sequence = ctamp.Sequence.load("stacking", scene)
    expected = strip_times(ctamp.filter(robot, scene, sequence).to_dict())
    with ThreadPoolExecutor(max_workers=4) as pool:
        answers = list(pool.map(lambda _: ctamp.filter(robot, scene, sequence), range(16)))
    assert all(strip_times(a.to_dict()) == expected for a in answers)
