"""Shared fixtures: the bundled specs and the command-line binary whose
``--json`` documents the Python results must equal."""

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
SPECS = sorted((REPO / "specs").glob("*.yaml"))
# Keys whose values are wall-clock measurements, not results.
TIMING_KEYS = {"timing", "identify_s"}


def strip_timing(doc):
    """The document without its timing fields (they differ run to run)."""
    if isinstance(doc, dict):
        return {k: strip_timing(v) for k, v in doc.items() if k not in TIMING_KEYS}
    if isinstance(doc, list):
        return [strip_timing(v) for v in doc]
    return doc


def find_cli():
    explicit = os.environ.get("PERSYS_PLAN_BIN")
    if explicit:
        return explicit
    for profile in ("debug", "release"):
        p = REPO / "target" / profile / "persys-plan"
        if p.is_file():
            return str(p)
    return shutil.which("persys-plan")


@pytest.fixture(scope="session")
def cli():
    """Runs the CLI and returns its parsed JSON output (any exit code but
    2 and 3, which mean bad input or an internal error)."""
    binary = find_cli()
    if binary is None:
        if os.environ.get("PERSYS_PLAN_REQUIRE_CLI"):
            pytest.fail("no persys-plan binary: run `cargo build` or set PERSYS_PLAN_BIN")
        pytest.skip("no persys-plan binary (cargo build, or set PERSYS_PLAN_BIN)")

    def run(*args):
        r = subprocess.run([binary, *map(str, args)], capture_output=True, text=True, cwd=REPO)
        assert r.returncode in (0, 1), f"exit {r.returncode}: {r.stderr}"
        return json.loads(r.stdout)

    return run


@pytest.fixture(params=SPECS, ids=lambda p: p.stem)
def spec_path(request):
    return request.param
