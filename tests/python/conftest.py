"""What every test of the Python module shares: where the project's files and the tsg program
are (ctest sets them; ./tsg python -m pytest tests/python finds them from here)."""

import os
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture
def examples():
    return pathlib.Path(os.environ.get("TSG_EXAMPLES_DIR", ROOT / "examples"))


@pytest.fixture
def fixtures():
    return ROOT / "tests" / "fixtures"


@pytest.fixture
def tsg_binary():
    binary = os.environ.get("TSG_BINARY", str(ROOT / "build" / "release" / "src" / "app" / "tsg"))
    if not os.path.exists(binary):
        pytest.skip(f"no tsg program at {binary} (set TSG_BINARY)")
    return binary
