"""Shared fixtures: the package under test (build/python on PYTHONPATH), the `ctamp` binary
for comparisons ($CTAMP_BINARY) and coarse kinematic maps built once by CTest
($CTAMP_TEST_MAPS, the python.maps fixture)."""

import json
import os
import subprocess

import pytest

import ctamp

# Keys that hold times, which differ between two runs of the same request.
TIME_KEYS = ("time_s", "_ms", "overhead_s")


def strip_times(document):
    """The document without its time fields (recursively)."""
    if isinstance(document, dict):
        return {k: strip_times(v) for k, v in document.items() if not k.endswith(TIME_KEYS)}
    if isinstance(document, list):
        return [strip_times(v) for v in document]
    return document


@pytest.fixture(scope="session")
def maps():
    path = os.environ.get("CTAMP_TEST_MAPS")
    if not path or not os.path.exists(path):
        pytest.fail("CTAMP_TEST_MAPS must name the coarse maps (run through ctest)")
    return path


@pytest.fixture(scope="session")
def robot(maps):
    return ctamp.Robot(maps=maps)


@pytest.fixture(scope="session")
def cli(maps):
    """Runs `ctamp ARGS... --maps MAPS --json` and returns (exit code, parsed stdout)."""
    binary = os.environ["CTAMP_BINARY"]

    def run(*args):
        p = subprocess.run([binary, *args, "--maps", maps, "--json"], capture_output=True,
                           text=True, check=False)
        return p.returncode, json.loads(p.stdout) if p.stdout.strip() else None

    return run
