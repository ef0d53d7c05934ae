"""Portability: does a seed give the same numbers whatever kernels the CPU would pick?

Runs one small free play and lab (the tests' tiny infant, in this process: `SerialExecutor`) in
child processes, each under another environment, and compares them trial by trial with the
portable default (tooluse_cli/kernels.py). The variants emulate other CPUs on this one: numpy with
its AVX2 (X86_V3) and AVX-512 (X86_V4) targets off, OpenBLAS forced to another core type,
llvmpipe to another vector width, each under the portable kernels (they must not matter) and
under `TOOLUSE_KERNELS=host` (where they may: the first diverging trial says where the last bit
comes from). Writes results/speed/portability.json.

    python benchmarks/portability.py [--variants NAME,...] [--out FILE]
    python benchmarks/portability.py --child OUT.json      (one run: what the parent compares)
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent

# What another CPU would choose, as environment: each is tried with the portable kernels on (it
# must change nothing) and off (TOOLUSE_KERNELS=host: it may).
EMULATED = {
    "numpy-without-avx2": {"NPY_DISABLE_CPU_FEATURES": "X86_V3 X86_V4 AVX512_ICL AVX512_SPR"},
    "numpy-without-avx512": {"NPY_DISABLE_CPU_FEATURES": "X86_V4 AVX512_ICL AVX512_SPR"},
    "openblas-sandybridge": {"OPENBLAS_CORETYPE": "Sandybridge"},
    "openblas-prescott": {"OPENBLAS_CORETYPE": "Prescott"},
    "llvmpipe-256": {"LP_NATIVE_VECTOR_WIDTH": "256"},
    "drake-without-avx2": {"DRAKE_DISABLE_CPU_FEATURES": "AVX2"},
    "drake-without-avx512": {"DRAKE_DISABLE_CPU_FEATURES": "AVX512F"},
    # glibc's libm picks FMA variants of exp, sin, ... by CPU when a process starts
    "libm-without-fma": {"GLIBC_TUNABLES": "glibc.cpu.hwcaps=-AVX2,-FMA"},
    # every choice above at once except libm's: a CPU with FMA3 but no AVX-512 and other
    # OpenBLAS and llvmpipe kernels (e.g. an AMD host against an Intel one)
    "all-at-once": {
        "NPY_DISABLE_CPU_FEATURES": "X86_V3 X86_V4 AVX512_ICL AVX512_SPR",
        "DRAKE_DISABLE_CPU_FEATURES": "AVX512F",
        "OPENBLAS_CORETYPE": "Sandybridge",
        "LP_NATIVE_VECTOR_WIDTH": "256",
    },
}


def variants() -> dict[str, dict[str, str]]:
    out = {"portable": {}, "host": {"TOOLUSE_KERNELS": "host"}}
    for name, env in EMULATED.items():
        out[f"portable+{name}"] = env
        out[f"host+{name}"] = {**env, "TOOLUSE_KERNELS": "host"}
    return out


def _digest(*arrays) -> str:
    import numpy as np

    h = hashlib.sha256()
    for a in arrays:
        h.update(np.ascontiguousarray(a).tobytes())
    return h.hexdigest()[:16]


def child(out: Path) -> None:
    """One tiny free play and lab in this process; every trial's outcome as a digest."""
    sys.path.insert(0, str(ROOT))
    from tests.settings import TINY, TINY_DETECTORS, TINY_SEED
    from tooluse_cli import kernels
    from tooluse_cli.config import load_config
    from tooluse_cli.executors import SerialExecutor
    from tooluse_cli.phases.free_play import FreePlay
    from tooluse_cli.phases.lab import run_infant_lab
    from tooluse_cli.plugins import lab_strategies, resolve_detectors

    cfg = load_config(overrides=TINY)
    trials: list[str] = []

    class Recording(SerialExecutor):
        def map(self, fn, items):
            results = super().map(fn, items)
            for r in results:
                trials.append(
                    [
                        _digest(r.end.posture, r.end.toy.xyz, r.end.toy.quat_wxyz, r.tip_path),
                        _digest(r.image_before, r.image_after, r.change.before, r.change.after),
                    ]
                )
            return results

    with Recording(cfg) as ex:
        library = FreePlay(cfg, TINY_SEED, resolve_detectors(cfg, TINY_DETECTORS), ex).run()
        free_play = len(trials)
        strategies = lab_strategies(cfg)
        lab = {}
        for strategy, sequences in (("planning", 5), ("trial-and-error", 2)):
            for condition in ("close", cfg.lab_far_condition):
                res = run_infant_lab(
                    cfg,
                    library,
                    sorted(library.skills),
                    strategies[strategy],
                    condition,
                    sequences,
                    2,
                    ex,
                )
                lab[f"{strategy}|{condition}"] = {
                    "success": res["success"],
                    "traces": res["traces"],
                }
    thetas = {n: _digest(s.theta) for n, s in sorted(library.skills.items())}
    out.write_text(
        json.dumps(
            {
                "kernels": kernels.record(),
                "trials": trials,
                "free_play_trials": free_play,
                "thetas": thetas,
                "lab": lab,
            }
        )
    )


def run_variant(env_extra: dict[str, str], out: Path) -> dict:
    env = {
        k: v
        for k, v in os.environ.items()
        if k
        not in (
            "NPY_DISABLE_CPU_FEATURES",
            "NPY_ENABLE_CPU_FEATURES",
            "OPENBLAS_CORETYPE",
            "OPENBLAS_NUM_THREADS",
            "LP_NATIVE_VECTOR_WIDTH",
            "DRAKE_DISABLE_CPU_FEATURES",
            "GLIBC_TUNABLES",
            "TOOLUSE_KERNELS",
        )
    }
    env.update(env_extra)
    subprocess.run(
        [sys.executable, str(Path(__file__).resolve()), "--child", str(out)],
        env=env,
        check=True,
        cwd=str(ROOT),
    )
    return json.loads(out.read_text())


def first_divergence(run: dict, reference: dict) -> dict:
    """The first trial whose outcome differs (None: none), in its physics (arm, toy, tool-tip
    path) and in its pictures (the abstraction and change masks), and whether the skills and
    the lab agree."""
    a, b = run["trials"], reference["trials"]

    def first(part):
        i = next((i for i, (x, y) in enumerate(zip(a, b)) if x[part] != y[part]), None)
        return min(len(a), len(b)) if i is None and len(a) != len(b) else i

    physics, pictures = first(0), first(1)
    firsts = [i for i in (physics, pictures) if i is not None]
    return {
        "first_diverging_trial": min(firsts) if firsts else None,
        "first_physics": physics,
        "first_pictures": pictures,
        "phase": None
        if not firsts
        else ("free play" if min(firsts) < reference["free_play_trials"] else "lab"),
        "trials": len(a),
        "same_thetas": run["thetas"] == reference["thetas"],
        "same_lab": run["lab"] == reference["lab"],
    }


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--child", type=Path)
    ap.add_argument("--variants", default=None, help="comma-separated names (default: all)")
    ap.add_argument("--out", type=Path, default=HERE / "results" / "speed" / "portability.json")
    args = ap.parse_args()
    if args.child:
        child(args.child)
        return
    import tempfile

    sys.path.insert(0, str(ROOT))
    from tooluse_cli.provenance import machine, versions

    chosen = variants()
    if args.variants:
        chosen = {k: chosen[k] for k in ["portable", *args.variants.split(",")]}
    report, runs = {}, {}
    with tempfile.TemporaryDirectory() as tmp:
        for name, env in chosen.items():
            t0 = time.perf_counter()
            runs[name] = run_variant(env, Path(tmp) / f"{name}.json")
            row = {
                "env": env,
                "wall_s": round(time.perf_counter() - t0, 1),
                "kernels": runs[name]["kernels"],
            }
            if name != "portable":
                row.update(first_divergence(runs[name], runs["portable"]))
            report[name] = row
            print(name, {k: v for k, v in row.items() if k not in ("kernels", "env")}, flush=True)
    args.out.write_text(
        json.dumps({"variants": report, "machine": machine(), "versions": versions()}, indent=1)
        + "\n"
    )
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
