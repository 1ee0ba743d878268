"""Shared helpers of the Python module's tests: the built hevsim executable (HEVSIM_EXECUTABLE,
set by ctest; else build/hevsim) and its JSON output, to compare the module with the CLI."""
import json
import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
DATA = REPO / "data"
HERE = pathlib.Path(__file__).resolve().parent


def executable() -> str:
    exe = os.environ.get("HEVSIM_EXECUTABLE") or str(REPO / "build" / "hevsim")
    if not os.path.exists(exe):
        pytest.fail(f"the hevsim executable {exe} is missing (build it; ctest sets HEVSIM_EXECUTABLE)")
    return exe


def cli(*args, check=True) -> subprocess.CompletedProcess:
    """Runs `hevsim ARGS...` and returns the finished process (text output)."""
    p = subprocess.run([executable(), *map(str, args)], capture_output=True, text=True, timeout=600)
    if check and p.returncode != 0:
        raise AssertionError(f"hevsim {' '.join(map(str, args))} failed ({p.returncode}): {p.stderr}")
    return p


def cli_json(*args):
    """`hevsim ARGS... --json`, parsed (Python's json reads each number back to the same double)."""
    return json.loads(cli(*args, "--json").stdout)


def copy_vehicle(tmp_path, name="reference-hev"):
    """A copy of a shipped vehicle's folder to edit: tmp/vehicles/car (its files name the shared
    maps as ../../components/..., so tmp/components links to the shipped ones)."""
    import shutil
    car = tmp_path / "vehicles" / "car"
    shutil.copytree(DATA / "vehicles" / name, car)
    (tmp_path / "components").symlink_to(DATA / "components")
    return car
