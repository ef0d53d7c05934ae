"""The CI example (examples/ci): the test runs the same script the workflow runs. The committed
reference was made under the portable kernels, so on any x86-64 CPU with FMA3 running them it
must match bit for bit, whichever CPU made it (docs/model.md, Reproducibility); only under the
host's own kernels, or without FMA3, does the test make its own reference first."""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from tooluse_cli import kernels

pytestmark = pytest.mark.sim  # every test here runs Drake or the CLI (tests/conftest.py)

EXAMPLE = Path(__file__).parents[1] / "examples" / "ci"


def run(script, *args, env):
    return subprocess.run(
        ["bash", str(script), *args], capture_output=True, text=True, env=env, timeout=900
    )


def test_the_workflow_runs_the_script_and_the_script_checks_the_numbers(tmp_path):
    workflow = (EXAMPLE / "tooluse-ci.yml").read_text()
    assert "examples/ci/reproduce.sh ci-result" in workflow and "reproduce.sh --check" in workflow
    assert "actions/cache" in workflow and "path: tooluse-runs" in workflow
    ci = tmp_path / "ci"
    shutil.copytree(EXAMPLE, ci)  # --update must not touch the repository
    env = {
        **os.environ,
        "TOOLUSE": f"{sys.executable} -m tooluse_cli",
        "STORE": str(tmp_path / "store"),
    }
    reference = json.loads((ci / "reference" / "summary.json").read_text())
    made_under = reference["provenance"].get("kernels") or {}
    travels = (
        made_under.get("mode") == "portable" == kernels.mode()
        and made_under.get("libm_fma") == kernels.cpu_has_fma() is not None
    )
    if not travels:
        made = run(ci / "reproduce.sh", "--update", str(tmp_path / "first"), env=env)
        assert made.returncode == 0, made.stderr
    same = run(ci / "reproduce.sh", str(tmp_path / "out"), env=env)
    assert same.returncode == 0, same.stdout + same.stderr
    assert "agree within 0" in same.stdout
    changed = json.loads((ci / "reference" / "summary.json").read_text())
    changed["cross_section"]["h1-planning"]["14"]["close"]["mean"] += 0.5
    (ci / "reference" / "summary.json").write_text(json.dumps(changed))
    differs = run(ci / "reproduce.sh", str(tmp_path / "out"), env=env)
    assert differs.returncode == 1 and "cross_section.h1-planning.14.close.mean" in differs.stdout
    check = run(ci / "reproduce.sh", "--check", str(tmp_path / "out"), env=env)
    held = json.loads((tmp_path / "out" / "summary.json").read_text())["claims"]
    assert check.returncode == (0 if all(held.values()) else 1)
