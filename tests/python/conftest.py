"""Shared fixtures: the CLI binary these bindings are compared with (CTest sets
ILGAP_BINARY) and a runner for it."""

import os
import subprocess

import pytest


@pytest.fixture(scope="session")
def ilgap_binary():
    path = os.environ.get("ILGAP_BINARY")
    if not path:
        pytest.fail("ILGAP_BINARY must name the ilgap executable (CTest sets it)")
    return path


@pytest.fixture
def cli(ilgap_binary):
    """Runs `ilgap ARGS...`; returns the CompletedProcess (text)."""

    def run(*args, check=True):
        result = subprocess.run(
            [ilgap_binary, *map(str, args)], capture_output=True, text=True, check=False
        )
        if check and result.returncode != 0:
            raise AssertionError(f"ilgap {' '.join(map(str, args))}: {result.stderr}")
        return result

    return run
