"""The `cmaes` plugin, installed (`pip install -e examples/tooluse-cmaes`) and found through its
real entry point: it honours the optimiser contract, lowers a known cost, and the same stream
gives the same skill."""

import numpy as np
import pytest

from tooluse_cli.config import load_config
from tooluse_cli.plugins import pick, skill_optimisers


def _factory():
    return pick(skill_optimisers(load_config()), "cmaes", "skill optimiser")


def _run(seed: int, updates: int = 40, dims: int = 10, samples: int = 8):
    """CMA-ES on a sphere centred at 1 from 0, sigma 0.5 per parameter; -> (mean, costs)."""
    opt = _factory().create(
        np.zeros(dims), np.full(dims, 0.5), np.random.default_rng(seed), samples, load_config()
    )
    costs = []
    for _ in range(updates):
        thetas = opt.ask()
        assert thetas.shape == (samples, dims)
        np.testing.assert_array_equal(thetas[0], opt.mean)  # the incumbent first
        cost = np.sum((thetas - 1.0) ** 2, axis=1)
        opt.tell(cost)
        costs.append(float(cost.mean()))
    return opt.mean, costs


def test_the_entry_point_names_the_plugin():
    factory = _factory()
    assert factory.name == "cmaes" and vars(factory)["_plugin"] == "cmaes"


def test_cmaes_lowers_a_known_cost():
    mean, costs = _run(0)
    start = 10.0  # the sphere at the start, 0
    assert np.sum((mean - 1.0) ** 2) < 0.05 * start
    assert np.mean(costs[-5:]) < 0.2 * np.mean(costs[:5])


def test_the_same_stream_gives_the_same_search_and_another_stream_another():
    """Its generator is seeded from the stream it is given (broken: an unseeded generator, or
    a fixed seed: the first or the second assertion fails)."""
    a, _ = _run(3, updates=5)
    b, _ = _run(3, updates=5)
    c, _ = _run(4, updates=5)
    np.testing.assert_array_equal(a, b)
    assert not np.allclose(a, c)


def test_sigma_is_per_parameter():
    """A first population is spread as N(theta, diag(sigma^2)), whatever the largest sigma."""
    sigma = np.array([1.0, 0.1, 0.01])
    opt = _factory().create(np.zeros(3), sigma, np.random.default_rng(0), 401, load_config())
    spread = opt.ask()[1:].std(axis=0)
    np.testing.assert_allclose(spread, sigma, rtol=0.15)


def test_too_few_samples_is_one_error_naming_the_plugin():
    from tooluse_cli.plugins import PluginError

    with pytest.raises(PluginError, match=r"'cmaes' of plugin 'cmaes' raised in create\(\).*>= 5"):
        _factory().create(np.zeros(3), 0.5, np.random.default_rng(0), 4, load_config())


def test_free_play_learns_the_same_skill_with_cmaes_twice():
    """Through the real loop: the tiny infant's T primitive from `far_side`, learned twice with
    `learning.search.optimiser=cmaes` on the same streams, is the same skill, and not PI^BB's."""
    from tooluse_cli.executors import SerialExecutor
    from tooluse_cli.phases.free_play import FreePlay
    from tooluse_cli.phases.free_play.learn import learn

    tiny = [
        "learning.search.samples=5",
        "learning.search.check_every=1",
        "learning.search.check_runs=2",
        "learning.search.discover_updates=1",
    ]

    def learned(optimiser):
        cfg = load_config(overrides=tiny + [f"learning.search.optimiser={optimiser}"])
        with SerialExecutor(cfg) as ex:
            play = FreePlay(cfg, 4, {}, ex)
            start = play.random_action(play.stream(0xE57, 1))[0]
            return learn(play, play.tasks["R"], [start], ["close"], 3)

    first, again, pibb = learned("cmaes"), learned("cmaes"), learned("pibb")
    np.testing.assert_array_equal(first, again)
    assert not np.array_equal(first, pibb)
