"""cmake --install puts a package that imports and runs from the prefix alone (no build
folder on sys.path)."""

import os
import pathlib
import subprocess
import sys

import pytest


def test_installed_package_imports_and_runs(tmp_path):
    build = os.environ.get("TSG_BUILD_DIR")
    if not build:
        pytest.skip("TSG_BUILD_DIR is not set (ctest sets it)")
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", build, "--prefix", str(prefix)], check=True,
                   capture_output=True)
    found = sorted(prefix.glob("lib/python*/*-packages/tensegrity/__init__.py"))
    assert len(found) == 1, list(prefix.rglob("*"))
    site = found[0].parent.parent
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(site)
    code = ("import tensegrity as t; r = t.bend(method='static'); "
            "print(t.__file__); print(r.ei_sim)")
    out = subprocess.run([sys.executable, "-c", code], env=env, check=True, capture_output=True,
                         text=True, cwd=tmp_path)
    file, ei = out.stdout.split()
    assert pathlib.Path(file).is_relative_to(prefix)
    assert float(ei) > 0
