"""Shared fixtures of the Python API tests. CTest sets PYTHONPATH to build/python, UAVRELAY_CLI
to the command-line tool and UAVRELAY_SOURCE_DIR to the source tree (tests/CMakeLists.txt)."""

import os
import pathlib
import subprocess

import pytest

import uavrelay

SOURCE_DIR = pathlib.Path(os.environ.get("UAVRELAY_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
FIXTURES = SOURCE_DIR / "tests" / "fixtures"
TINY = SOURCE_DIR / "scenarios" / "example-tiny.json"

# A small scenario that the solver cannot serve completely (FD: 4 of 5 in about 9 SCA
# iterations, ~2 s): the generator's keys as keyword arguments.
PARTIAL_REQUEST = dict(preset="paper-default", seed=1, K=5, data_min_mbit=200, data_max_mbit=300, N=40,
                       start_max=20, end_min=20, end_max=30)


def cli_path():
    path = os.environ.get("UAVRELAY_CLI")
    if not path:
        pytest.skip("UAVRELAY_CLI is not set (run the tests through ctest)")
    return path


def run_cli(*args, check=True):
    """Runs the command-line tool; returns the CompletedProcess (text)."""
    completed = subprocess.run([cli_path(), *map(str, args)], capture_output=True, text=True, timeout=300)
    if check and completed.returncode != 0:
        raise AssertionError(f"uavrelay {' '.join(map(str, args))} exited {completed.returncode}:\n"
                             f"{completed.stdout}\n{completed.stderr}")
    return completed


@pytest.fixture(scope="session")
def tiny():
    return uavrelay.read_scenario(str(TINY))


@pytest.fixture(scope="session")
def tiny_fd(tiny):
    """The tiny example solved in FD (3 of 3 served, ~0.2 s)."""
    return uavrelay.solve(tiny, "fd")
