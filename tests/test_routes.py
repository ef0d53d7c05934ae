"""The route probe (phases/routes.py) on the tiny real infant: what it runs and that it is
deterministic."""

import numpy as np
import pytest

from tooluse_cli.executors import SerialExecutor
from tooluse_cli.phases.routes import route_rates

pytestmark = pytest.mark.sim  # every test here runs Drake or the CLI (tests/conftest.py)


def test_routes_cover_every_skill_and_every_hook_then_r(tiny_cfg, tiny_library):
    with SerialExecutor(tiny_cfg) as ex:
        far = route_rates(tiny_cfg, tiny_library, ex, "far_side", 2)
        again = route_rates(tiny_cfg, tiny_library, ex, "far_side", 2)
        close_r = route_rates(tiny_cfg, tiny_library, ex, "close", 2, ["R"])
    skills = set(tiny_library.skills)
    assert set(far.single) == skills and set(far.then_r) == skills - {"R"}
    for rate in [*far.single.values(), *far.then_r.values()]:
        assert rate in (0.0, 0.5, 1.0)
    assert far == again
    assert set(close_r.single) == {"R"} and close_r.then_r == {}
    d = far.as_dict()
    assert d["best_single"] == max(far.single.values())
    assert d["best_hook"] in far.then_r and d["best_hook_then_R"] == max(far.then_r.values())


def test_without_r_there_are_no_pairs(tiny_cfg, tiny_library):
    lib = tiny_library.restricted([n for n in tiny_library.skills if n != "R"])
    with SerialExecutor(tiny_cfg) as ex:
        routes = route_rates(tiny_cfg, lib, ex, "far_side", 1)
    assert routes.then_r == {} and routes.best_pair() == (None, 0.0)
    assert np.isfinite(list(routes.single.values())).all()
