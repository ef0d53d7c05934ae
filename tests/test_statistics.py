"""The study's statistics on curves whose answers are known."""

import numpy as np
import pytest

from tooluse_cli.study.statistics import bootstrap_ci, mean_se, pearson_r, suddenness


def test_mean_and_standard_error():
    m, se = mean_se([0.0, 1.0, 1.0, 0.0])
    assert m == 0.5 and se == pytest.approx(np.std([0, 1, 1, 0], ddof=1) / 2)
    assert mean_se([0.3, np.nan]) == (0.3, 0.0)


def test_pearson_r():
    assert pearson_r([0, 1, 2, 3], [0, 2, 4, 6]) == pytest.approx(1.0)
    assert pearson_r([0, 1, 2, 3], [3, 2, 1, 0]) == pytest.approx(-1.0)
    assert np.isnan(pearson_r([1, 1, 1], [0, 1, 2]))
    with pytest.raises(ValueError, match="same length"):
        pearson_r([1, 2], [1, 2, 3])


def test_suddenness_tells_a_step_from_a_ramp():
    step = [0, 0, 0, 1, 1, 1]
    ramp = [0, 0.2, 0.4, 0.6, 0.8, 1.0]
    assert suddenness(step) == 1.0
    assert suddenness(ramp) == pytest.approx(0.2)
    assert suddenness([0, 0.6, 0.5, 1.0, 1.0, 1.0]) == pytest.approx(0.6 / 1.1)
    assert np.isnan(suddenness([0.9, 1.0, 0.95, 1.0]))  # no development
    assert np.isnan(suddenness([0, 0, 0, 0]))


def test_bootstrap_ci_brackets_the_mean_and_separates_groups():
    rng = np.random.default_rng(0)
    sudden = [1.0, 0.9, 1.0, 0.8, 1.0, 0.95, 1.0, 0.85, 1.0, 0.9]
    gradual = [0.3, 0.25, 0.4, 0.2, 0.35, 0.3, 0.25, 0.45, 0.3, 0.2]
    m1, lo1, hi1 = bootstrap_ci(sudden, rng)
    m2, lo2, hi2 = bootstrap_ci(gradual, rng)
    assert lo1 <= m1 <= hi1 and lo2 <= m2 <= hi2
    assert lo1 > hi2  # CIs apart
    assert all(np.isnan(bootstrap_ci([np.nan], rng)))  # nothing to bootstrap
