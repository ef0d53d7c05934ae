"""Statistics of the study (numpy only): group curves, Pearson r, suddenness, bootstrap CIs."""

from __future__ import annotations

import numpy as np


def at_least(share: float, n: int) -> int:
    """How many of `n` infants a share of them asks for: 0.8 of 10 is 8 (the epsilon keeps a
    share given as a decimal from rounding up to 9)."""
    return int(np.ceil(share * n - 1e-9))


def mean_se(values) -> tuple[float, float]:
    """Mean and standard error (sample s.d. / sqrt(n)) of the finite values."""
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    if len(v) == 0:
        return float("nan"), float("nan")
    se = float(v.std(ddof=1) / np.sqrt(len(v))) if len(v) > 1 else 0.0
    return float(v.mean()), se


def pearson_r(x, y) -> float:
    """Pearson correlation of two curves; NaN when either is constant."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    if x.shape != y.shape or len(x) < 2:
        raise ValueError(f"need two curves of the same length >= 2, got {x.shape} and {y.shape}")
    dx, dy = x - x.mean(), y - y.mean()
    den = np.sqrt((dx**2).sum() * (dy**2).sum())
    return float((dx * dy).sum() / den) if den > 0 else float("nan")


def suddenness(curve, min_rise: float = 0.2) -> float:
    """How much of an individual curve's rise happens in one age step: the largest single gain
    over the sum of all gains (1 = a step, 1/(steps) = a steady ramp). NaN for a curve that
    rises by less than `min_rise` in all: it has no development to be sudden about."""
    gains = np.clip(np.diff(np.asarray(curve, float)), 0.0, None)
    total = gains.sum()
    return float(gains.max() / total) if total >= min_rise else float("nan")


def bootstrap_ci(
    values, rng: np.random.Generator, n_boot: int = 2000, level: float = 0.95
) -> tuple[float, float, float]:
    """(mean, low, high): percentile bootstrap CI of the mean of the finite values."""
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    if len(v) == 0:
        return float("nan"), float("nan"), float("nan")
    means = rng.choice(v, size=(n_boot, len(v)), replace=True).mean(axis=1)
    a = (1 - level) / 2
    return float(v.mean()), float(np.quantile(means, a)), float(np.quantile(means, 1 - a))
