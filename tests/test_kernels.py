"""The portable kernels (tooluse_cli/kernels.py): pinned before numpy, OpenBLAS, Drake and
llvmpipe load, in this process and in every process started from it, so that a seed gives the
same numbers whatever the CPU would choose; `TOOLUSE_KERNELS=host` leaves the environment alone."""

import json
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

from tooluse_cli import kernels

pytestmark = pytest.mark.sim  # every test here runs Drake or the CLI (tests/conftest.py)

ROOT = Path(__file__).resolve().parent.parent
PROBE = (
    "import json, tooluse_cli.kernels as k, numpy; "
    "print(json.dumps({**k.record(), 'env': {n: __import__('os').environ.get(n) for n in k.PINS}}))"
)


def _clean_env(**extra):
    env = {k: v for k, v in os.environ.items() if k not in (*kernels.PINS, kernels.ENV)}
    return {**env, **extra}


def _record(**extra) -> dict:
    out = subprocess.run(
        [sys.executable, "-c", PROBE],
        env=_clean_env(**extra),
        capture_output=True,
        text=True,
        check=True,
        cwd=ROOT,
    )
    return json.loads(out.stdout)


def test_importing_tooluse_pins_every_kernel_choice_before_numpy_loads():
    rec = _record()
    assert rec["mode"] == "portable" and rec["this_process_pinned"]
    assert rec["numpy_simd"] == []  # numpy's baseline loops only
    assert rec["openblas_core"] in (None, "Nehalem")
    for key, value in kernels.PINS.items():
        assert rec["env"][key] == value  # and so every spawned worker's
    # what a host would choose instead is overridden, not merely added to
    other = _record(
        NPY_DISABLE_CPU_FEATURES="X86_V4",
        OPENBLAS_CORETYPE="Sandybridge",
        DRAKE_DISABLE_CPU_FEATURES="AVX512F",
        NPY_ENABLE_CPU_FEATURES="X86_V3",
    )
    assert other["env"] == rec["env"] and other["numpy_simd"] == []


def test_host_kernels_leave_the_environment_as_it_is():
    rec = _record(TOOLUSE_KERNELS="host", OPENBLAS_CORETYPE="Sandybridge")
    assert rec["mode"] == "host" and not rec["this_process_pinned"]
    assert (
        rec["env"]["OPENBLAS_CORETYPE"] == "Sandybridge"
        and rec["env"]["NPY_DISABLE_CPU_FEATURES"] is None
    )


def test_an_unknown_kernel_mode_is_one_error_line():
    out = subprocess.run(
        [str(Path(sys.executable).parent / "tooluse"), "plugins"],
        capture_output=True,
        text=True,
        env=_clean_env(TOOLUSE_KERNELS="fastest"),
        cwd=ROOT,
    )
    assert out.returncode == 2
    assert out.stderr.strip().splitlines() == [
        "error: TOOLUSE_KERNELS='fastest': use one of portable, host"
    ]


def test_another_cpus_choices_give_bit_identical_free_play_and_lab(tmp_path):
    """The tiny infant's free play and lab, trial by trial, under the portable default and
    under what other CPUs would choose (numpy and Drake without AVX2/AVX-512, another OpenBLAS
    core, llvmpipe at 256 bits): the same outcome of every trial, skills and lab results
    (benchmarks/portability.py measures the same with the kernels left to the host)."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    try:
        import portability
    finally:
        sys.path.pop(0)
    runs = {"portable": {}, "other-cpu": portability.EMULATED["all-at-once"]}
    with ThreadPoolExecutor(2) as pool:
        done = dict(
            zip(
                runs,
                pool.map(
                    lambda kv: portability.run_variant(kv[1], tmp_path / f"{kv[0]}.json"),
                    runs.items(),
                ),
            )
        )
    assert done["portable"]["free_play_trials"] > 20
    diff = portability.first_divergence(done["other-cpu"], done["portable"])
    assert diff["first_diverging_trial"] is None and diff["same_thetas"] and diff["same_lab"], diff
