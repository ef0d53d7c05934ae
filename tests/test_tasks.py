"""What the skills' outcomes and costs are, on real trials: P is a pull; an event skill's cost."""
import numpy as np
import pytest

from tooluse_cli.config import load_config
from tooluse_cli.mind.tasks import PullTask, detour, make_tasks
from tooluse_cli.phases.intrinsic import resolve_detectors
from tooluse_cli.phases.rollouts import rollout_of
from tooluse_cli.sim.scripted import blade_path, scripted_action


def test_detour_is_the_farthest_sideways_from_the_straight_way():
    straight = np.c_[np.linspace(0, 1, 11), np.zeros(11), np.zeros(11)]
    bowed = straight.copy()
    bowed[5, 1] = 0.08
    assert detour(straight) == 0.0
    assert abs(detour(bowed) - 0.08) < 1e-12


def test_going_round_the_toy_from_close_is_not_a_pull(world, ik, cfg):
    """From `close` the blade is hooked behind the toy: the tip can reach the retrieval area
    without touching the toy only by going round it, which is not P (paper Fig. 6: `close`
    does not afford P) unless the detour limit is loosened."""
    start = world.condition_state("close")
    x, y = cfg.conditions["close"].toy_xy
    area = cfg.scene.area_centre
    # into the area's north strip: the blade reaches the table only north of x = 0.47
    round_it = [(x + 0.04, y + 0.12, 0.03), (x - 0.06, y + 0.12, 0.03), (area[0] + 0.035, area[1], 0.03)]
    r = rollout_of(world, world.run_trial(blade_path(ik, start.posture, round_it, tilt_deg=40.0,
                                                    yaw_deg=45.0), start))
    assert np.linalg.norm(r.toy_displacement[:2]) < cfg.learning.pull_toy_tolerance
    assert detour(r.tip_path) > cfg.learning.pull_max_detour
    assert not PullTask(cfg).success(r)
    loose = load_config(overrides=["learning.pull_max_detour=0.5"])
    assert PullTask(loose).success(r)
    assert PullTask(cfg).cost(r) > PullTask(loose).cost(r)


def test_no_outcome_costs_an_event_skill_more_than_nothing_happening_but_a_long_push(world, ik, cfg):
    """N's cost: a push north earns, a push the wrong way (south) costs no more than a miss,
    so a skill whose event comes from some conditions only is not pushed to do nothing; except
    that moving the toy further than `event_push_limit` (the scripted S drags it ~10 cm) costs
    what it goes beyond, whatever the event (an event skill is a push, not a retrieval)."""
    from tooluse_cli.mind.tasks import seen_shift
    start = world.condition_state("close")
    xy = cfg.conditions["close"].toy_xy
    rs = {kind: rollout_of(world, world.run_trial(scripted_action(ik, start.posture, xy, kind), start))
          for kind in ("N", "S", "miss")}
    task = make_tasks(cfg, resolve_detectors(cfg, ["N"]))["N"]
    cost = {kind: task.cost(r) for kind, r in rs.items()}
    shift = seen_shift(rs["S"].change)
    assert shift > 0.08
    assert cost["N"] < -0.2 and cost["miss"] == 0.0
    assert cost["S"] == pytest.approx(shift - cfg.learning.event_push_limit)
    no_limit = load_config(overrides=["learning.event_push_limit=0.2"])
    assert make_tasks(no_limit, resolve_detectors(no_limit, ["N"]))["N"].cost(rs["S"]) == 0.0
    stiff = load_config(overrides=["learning.event_push_penalty=10"])
    assert make_tasks(stiff, resolve_detectors(stiff, ["N"]))["N"].cost(rs["S"]) == pytest.approx(10 * cost["S"])
