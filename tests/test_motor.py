"""DMP and PI^BB behaviour."""

import numpy as np
import pytest

from tooluse_cli.bodies import kinematics as kin
from tooluse_cli.motor import DMP, PIBB


def test_zero_weights_converge_to_goal_from_start():
    dmp = DMP()
    goal = np.deg2rad([-30, 60, 10, 30, 0, -30, 0])
    q = dmp.rollout(dmp.join(np.zeros((7, dmp.n_basis)), goal), kin.Q_HOME)
    assert q.shape == (7, dmp.samples)
    np.testing.assert_allclose(q[:, 0], kin.Q_HOME)
    np.testing.assert_allclose(q[:, -1], goal, atol=np.deg2rad(0.5))


def test_weights_bend_the_path_and_range_is_enforced():
    dmp = DMP()
    rng = np.random.default_rng(0)
    theta = np.r_[rng.normal(0, 1.0, 7 * dmp.n_basis), kin.Q_MAX + 1.0]
    q = dmp.rollout(theta, kin.Q_HOME)
    straight = dmp.rollout(np.r_[np.zeros(7 * dmp.n_basis), kin.Q_MAX], kin.Q_HOME)
    assert np.all(q >= kin.Q_MIN[:, None] - 1e-12) and np.all(q <= kin.Q_MAX[:, None] + 1e-12)
    assert np.abs(q - straight).max() > 0.05


def test_batch_equals_single_rollouts():
    dmp = DMP(n_basis=6, samples=51)
    thetas = np.random.default_rng(1).normal(0, 0.3, (3, dmp.n_params))
    batch = dmp.rollout(thetas, kin.Q_HOME)
    for k in range(3):
        np.testing.assert_allclose(batch[k], dmp.rollout(thetas[k], kin.Q_HOME))


def test_duration_scaling_is_resampling():
    """The DMP lives in phase time: a trial of any duration plays the same path; sampling it
    twice as densely (same integration step) gives the same points."""
    theta = np.r_[
        np.random.default_rng(2).normal(0, 0.3, 70), np.deg2rad([-30, 60, 10, 30, 0, -30, 0])
    ]
    coarse = DMP(samples=51, substeps=8).rollout(theta, kin.Q_HOME)
    fine = DMP(samples=101, substeps=4).rollout(theta, kin.Q_HOME)
    np.testing.assert_allclose(fine[:, ::2], coarse, atol=1e-12)


def test_pibb_minimises_a_known_cost():
    rng = np.random.default_rng(0)
    target = np.array([1.0, -2.0, 0.5, 3.0])
    opt = PIBB(np.zeros(4), 1.0, rng, n_samples=10, h=10.0, decay=0.95)
    for _ in range(60):
        thetas = opt.ask()
        opt.tell(np.sum((thetas - target) ** 2, axis=1))
    assert np.linalg.norm(opt.theta - target) < 0.2
    assert opt.best_cost < 0.1


def test_tell_without_ask_is_an_error():
    with pytest.raises(RuntimeError, match="without ask"):
        PIBB(np.zeros(2), 1.0, np.random.default_rng(0)).tell([1.0, 2.0])


def test_plateau_stops_once_the_cost_has_not_fallen_for_patience_updates():
    from tooluse_cli.motor import Plateau

    def stops(patience, costs=(5.0, 4.0, 4.5, 3.9, 4.0, 4.1, 3.0)):
        plateau = Plateau(patience)
        return next((i + 1 for i, c in enumerate(costs) if plateau.stalled(c)), None)

    assert stops(1) == 3  # 4.5 is not below 4.0
    assert stops(2) == 6  # 4.0 and 4.1 are not below 3.9
    assert stops(3) is None and stops(None) is None
