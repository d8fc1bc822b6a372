"""Shared fixtures: the perigran command and the source tree, from the environment ctest sets."""
import os
import subprocess

import pytest

SOURCE = os.environ.get("PERIGRAN_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
EXE = os.environ.get("PERIGRAN_EXECUTABLE", os.path.join(SOURCE, "build", "perigran"))
PAPER = os.path.join(SOURCE, "examples", "scenes", "paper.toml")


def perigran_cli(*args, check=True):
    """Runs the perigran command; returns (exit status, stdout + stderr)."""
    p = subprocess.run([EXE, *args], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"perigran {' '.join(args)} exited {p.returncode}:\n{p.stdout}")
    return p.returncode, p.stdout


@pytest.fixture
def paper():
    return PAPER
