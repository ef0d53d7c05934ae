"""DMP and PI^BB behaviour."""

import numpy as np
import pytest

from tooluse_cli.bodies import kinematics as kin
from tooluse_cli.config import load_config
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
    assert np.linalg.norm(opt.mean - target) < 0.2
    assert opt.best_cost < 0.1


def test_the_built_in_optimisers_run_their_mean_first_in_every_ask():
    """The incumbent (dmpbbo's first_is_mean): both built-ins' first sample is their mean."""
    from tooluse_cli.motor.optimisers import BUILT_IN

    cfg = load_config()
    for factory in BUILT_IN:
        opt = factory.create(np.ones(3), 0.5, np.random.default_rng(0), 6, cfg)
        for _ in range(3):
            thetas = opt.ask()
            np.testing.assert_array_equal(thetas[0], opt.mean)
            assert not np.array_equal(thetas[1], opt.mean)
            opt.tell(np.sum(thetas**2, axis=1))


def test_tell_without_ask_is_an_error():
    with pytest.raises(RuntimeError, match="without ask"):
        PIBB(np.zeros(2), 1.0, np.random.default_rng(0)).tell([1.0, 2.0])


def test_random_search_minimises_a_known_cost_and_both_optimisers_fit_the_seam():
    from tooluse_cli.motor.optimisers import RandomSearch, SkillOptimiser

    target = np.array([1.0, -2.0, 0.5, 3.0])
    opt = RandomSearch(np.zeros(4), 1.0, np.random.default_rng(0), samples=10, decay=0.97)
    start = float(np.sum(target**2))
    for _ in range(80):
        thetas = opt.ask()
        assert thetas.shape == (opt.samples, 4)
        opt.tell(np.sum((thetas - target) ** 2, axis=1))
    assert np.sum((opt.mean - target) ** 2) < 0.05 * start
    assert isinstance(opt, SkillOptimiser) and isinstance(
        PIBB(np.zeros(2), 1.0, None), SkillOptimiser
    )
    with pytest.raises(RuntimeError, match="without ask"):
        opt.tell([1.0] * 10)


def test_the_shape_subspace_is_smooth_per_joint_and_keeps_the_goal_whole():
    from tooluse_cli.motor.subspace import shape_basis, subspace_sigma

    B = shape_basis(10, 3)
    assert B.shape == (77, 28)
    for j in range(7):  # joint j's shapes move joint j's weights only, smoothly, at most by 1
        block = B[10 * j : 10 * (j + 1), 3 * j : 3 * (j + 1)]
        assert np.count_nonzero(B[:, 3 * j : 3 * (j + 1)]) == np.count_nonzero(block)
        assert np.allclose(block[:, 0], 1.0) and np.abs(block).max() == pytest.approx(1.0)
        for degree in range(3):  # smooth: a polynomial's slope turns at most degree - 1 times
            slope = np.sign(np.round(np.diff(block[:, degree]), 12))
            assert np.count_nonzero(np.diff(slope[slope != 0])) <= max(degree - 1, 0)
    np.testing.assert_array_equal(B[70:, 21:], np.eye(7))
    assert np.linalg.matrix_rank(B) == 28
    sigma = np.r_[np.full(70, 0.25), np.full(7, 0.15)]
    np.testing.assert_allclose(subspace_sigma(B, sigma), np.r_[np.full(21, 0.25), np.full(7, 0.15)])
    with pytest.raises(ValueError, match="directions"):
        shape_basis(3, 4)


def test_a_subspace_search_keeps_the_start_and_moves_only_in_its_span():
    """search_skill with a basis: every evaluated vector is the start plus a combination of the
    basis' directions (the start itself kept exactly), and the search lowers a cost whose best
    lies in the span."""
    from tooluse_cli.config import FinalConfig
    from tooluse_cli.motor.optimisers import PibbFactory
    from tooluse_cli.motor.subspace import shape_basis
    from tooluse_cli.phases.free_play.search import Plan, search_skill

    cfg = load_config()
    B = shape_basis(10, 2)
    rng = np.random.default_rng(3)
    start = rng.normal(0, 0.5, 77)
    best = start + B @ rng.normal(0, 0.5, B.shape[1])
    seen = []

    def evaluate(thetas, conditions, part):
        seen.extend(np.atleast_2d(thetas))
        return np.sum((np.atleast_2d(thetas) - best) ** 2, axis=1)

    factory = PibbFactory()
    theta, trace = search_skill(
        Plan([start], ["close"], np.full(77, 0.25), 20, B),
        lambda x0, s: factory.create(x0, s, np.random.default_rng(4), 8, cfg),
        evaluate,
        FinalConfig(candidates=1, repeats=1),
    )
    np.testing.assert_array_equal(seen[0], start)
    z, *_ = np.linalg.lstsq(B, np.array(seen).T - start[:, None], rcond=None)
    np.testing.assert_allclose(B @ z, np.array(seen).T - start[:, None], atol=1e-9)
    assert np.sum((theta - best) ** 2) < 0.2 * np.sum((start - best) ** 2)
    assert trace.update_costs[-1] < trace.update_costs[0]
