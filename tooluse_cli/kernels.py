"""Portable kernels: the same seed and config give the same numbers on any x86-64 CPU.

Contact amplifies a last-bit difference into another trial (docs/model.md, Reproducibility), and
three libraries choose their arithmetic by the CPU they find when they load:
- numpy dispatches its loops by CPU feature (numpy 2.x on x86-64: X86_V3 = AVX2/FMA3, X86_V4 =
  AVX-512, ...): `NPY_DISABLE_CPU_FEATURES` turns every dispatched target off, so numpy's
  baseline loops (X86_V2) run on every machine;
- numpy's OpenBLAS (built DYNAMIC_ARCH) picks its kernels by CPU (Haswell, Zen, SkylakeX, ...):
  `OPENBLAS_CORETYPE` pins the Nehalem kernels (the SSE4.2 level numpy itself requires), one
  thread so that no reduction is split by the core count;
- Drake dispatches its pose arithmetic by CPU too (Highway: AVX2 or AVX-512 where found), which
  changed a trial's arm path from its first step (benchmarks/README.md, Portability):
  `DRAKE_DISABLE_CPU_FEATURES` turns both off (Drake reads NumPy's variable when its own is unset);
- Mesa's llvmpipe, which renders the camera, compiles its shaders for the host's vector width:
  `LP_NATIVE_VECTOR_WIDTH` pins 128 bits (SSE, on every x86-64).
Each is read when its library loads, so `pin()` runs when `tooluse_cli` is imported, before it
imports numpy or Drake, and the spawned workers inherit the environment.

`TOOLUSE_KERNELS=host` leaves the environment as it is (the host's fastest kernels; numbers then
hold on machines with the same CPU features only).
"""

from __future__ import annotations

import os
import sys

ENV = "TOOLUSE_KERNELS"
CHOICES = ("portable", "host")

# numpy 2.x's x86 dispatch targets, and numpy 1.26's; names a version does not know are ignored.
_NUMPY_DISPATCHED = (
    "X86_V3 X86_V4 AVX512_ICL AVX512_SPR "
    "SSSE3 SSE41 POPCNT SSE42 AVX F16C FMA3 AVX2 AVX512F AVX512CD AVX512_KNL "
    "AVX512_KNM AVX512_SKX AVX512_CLX AVX512_CNL AVX512FP16"
)
PINS = {
    "NPY_DISABLE_CPU_FEATURES": _NUMPY_DISPATCHED,
    "DRAKE_DISABLE_CPU_FEATURES": "AVX2 FMA3 AVX512F",
    "NPY_ENABLE_CPU_FEATURES": None,  # would re-enable targets: removed
    "OPENBLAS_CORETYPE": "Nehalem",
    "OPENBLAS_NUM_THREADS": "1",
    "LP_NATIVE_VECTOR_WIDTH": "128",
}
# The settings provenance records, pinned or not.
RECORDED = tuple(PINS)

_state: dict[str, object] = {}


def mode() -> str:
    """'portable' (the default) or 'host'; an unknown value is 'invalid' (refused by `check`)."""
    want = os.environ.get(ENV, "portable").strip().lower() or "portable"
    return want if want in CHOICES else "invalid"


def check() -> None:
    """UserError for an unknown TOOLUSE_KERNELS (the CLI calls it before any work)."""
    if mode() == "invalid":
        from tooluse_cli.errors import UserError

        raise UserError(f"{ENV}={os.environ[ENV]!r}: use one of {', '.join(CHOICES)}")


def pin() -> None:
    """Set the portable kernels' environment (mode 'portable'), for this process's libraries not
    yet loaded and for every process started from it. Idempotent."""
    if _state:
        return
    _state["numpy_loaded_first"] = "numpy" in sys.modules
    if mode() != "portable":
        return
    for key, value in PINS.items():
        if value is None:
            os.environ.pop(key, None)
        else:
            os.environ[key] = value


def record() -> dict:
    """What provenance keeps: the mode, the settings in this process's environment, and whether
    numpy here runs pinned (it cannot be when something imported numpy before tooluse_cli)."""
    pinned_here = mode() == "portable" and not _state.get("numpy_loaded_first", False)
    return {
        "mode": mode(),
        "this_process_pinned": pinned_here,
        "settings": {k: os.environ.get(k) for k in RECORDED},
        "numpy_simd": numpy_simd(),
        "openblas_core": openblas_core(),
        # glibc's libm picks its FMA variants by CPU (not pinned: docs/model.md)
        "libm_fma": cpu_has_fma(),
    }


def cpu_has_fma() -> bool | None:
    """Whether this CPU has FMA3 (None where /proc/cpuinfo is not there)."""
    try:
        with open("/proc/cpuinfo", encoding="utf-8", errors="replace") as f:
            flags = next((line for line in f if line.startswith("flags")), "")
    except OSError:
        return None
    return " fma " in f" {flags.split(':', 1)[-1].strip()} "


def numpy_simd() -> list[str] | None:
    """The dispatched SIMD targets numpy uses in this process (none when pinned)."""
    try:
        from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__
    except ImportError:
        return None
    return [k for k in __cpu_dispatch__ if __cpu_features__.get(k)]


def openblas_core() -> str | None:
    """The kernel family numpy's OpenBLAS runs in this process (e.g. 'Nehalem', 'Haswell')."""
    import ctypes
    import glob

    import numpy

    for path in sorted(
        glob.glob(os.path.join(os.path.dirname(numpy.__file__) + ".libs", "*openblas*"))
    ):
        try:
            lib = ctypes.CDLL(path)
        except OSError:
            continue
        for name in (
            "scipy_openblas_get_corename64_",
            "scipy_openblas_get_corename",
            "openblas_get_corename64_",
            "openblas_get_corename",
        ):
            fn = getattr(lib, name, None)
            if fn is not None:
                fn.restype = ctypes.c_char_p
                return fn().decode()
    return None
