"""Every script in examples/python runs to its end (with its long parts shortened by
TSG_EXAMPLE_QUICK=1, which each script reads)."""

import os
import pathlib
import subprocess
import sys

import pytest

EXAMPLES = pathlib.Path(__file__).resolve().parents[2] / "examples" / "python"
SCRIPTS = sorted(EXAMPLES.glob("*.py"))


def test_there_are_examples():
    assert len(SCRIPTS) >= 3


@pytest.mark.parametrize("script", SCRIPTS, ids=[s.name for s in SCRIPTS])
def test_example_runs(script, tmp_path):
    env = dict(os.environ, TSG_EXAMPLE_QUICK="1", MPLBACKEND="Agg")
    out = subprocess.run([sys.executable, str(script), "--out", str(tmp_path)], env=env,
                         capture_output=True, text=True, timeout=900)
    assert out.returncode == 0, out.stdout + out.stderr
    assert any(tmp_path.iterdir()), "the example wrote nothing"
