"""What the skills' outcomes and costs are, on real trials: P is a pull; an event skill's cost."""

import numpy as np
import pytest

from tests.test_physics import scripted
from tooluse_cli.config import load_config
from tooluse_cli.mind.tasks import PullTask, detour, make_tasks
from tooluse_cli.phases.rollouts import rollout_of
from tooluse_cli.plugins import resolve_detectors


def test_detour_is_the_farthest_sideways_from_the_straight_way():
    straight = np.c_[np.linspace(0, 1, 11), np.zeros(11), np.zeros(11)]
    bowed = straight.copy()
    bowed[5, 1] = 0.08
    assert detour(straight) == 0.0
    assert abs(detour(bowed) - 0.08) < 1e-12


def test_each_directional_skill_needs_the_blade_behind_the_toy_along_its_push():
    """EventTask.pushed_from_behind for the four built-in directions (world +x North, -y East):
    the blade's centre must end on the side the push came from; T has no side."""
    from types import SimpleNamespace

    from tooluse_cli.bodies.state import ToyPose, WorldState

    cfg = load_config()
    tasks = make_tasks(cfg, resolve_detectors(cfg, None))
    toy = np.array([0.5, -0.26, 0.03])
    behind = {"N": (-0.03, 0.0), "S": (0.03, 0.0), "E": (0.0, 0.03), "W": (0.0, -0.03)}
    for name, (dx, dy) in behind.items():
        for sign in (1, -1):
            r = SimpleNamespace(
                tip_end=toy + [sign * dx, sign * dy, 0.0],
                end=WorldState(np.zeros(7), ToyPose(toy, np.array([1.0, 0, 0, 0]))),
            )
            assert tasks[name].pushed_from_behind(r) == (sign == 1), (name, sign)
    assert tasks["T"].side is None
    off = load_config(overrides=["learning.event.push_side=false"])
    assert make_tasks(off, resolve_detectors(off, None))["S"].side is None


def test_a_push_span_asks_the_toy_on_the_blades_middle_across_the_push():
    """learning.event.push_span: besides being behind the toy along the push, the blade's
    centre must end within the span of the toy's centre across it (S: sideways, W: north or
    south); unset, anywhere along the blade."""
    from types import SimpleNamespace

    from tooluse_cli.bodies.state import ToyPose, WorldState

    toy = np.array([0.5, -0.26, 0.03])

    def behind(name, along, across, span=0.03):
        cfg = load_config(overrides=[] if span is None else [f"learning.event.push_span={span}"])
        task = make_tasks(cfg, resolve_detectors(cfg, None))[name]
        side = np.asarray(task.side)
        blade = -along * side + across * np.array([-side[1], side[0]])
        r = SimpleNamespace(
            tip_end=toy + [*blade, 0.0],
            end=WorldState(np.zeros(7), ToyPose(toy, np.array([1.0, 0, 0, 0]))),
        )
        return task.pushed_from_behind(r)

    for name in ("S", "W"):
        assert behind(name, 0.035, 0.02) and behind(name, 0.035, -0.029)
        assert not behind(name, 0.035, 0.05) and not behind(name, 0.035, -0.031)
        assert not behind(name, -0.035, 0.0)  # in front: the side rule, span or not
        assert behind(name, 0.035, 0.07, span=None)


@pytest.mark.sim
def test_going_round_the_toy_from_close_is_not_a_pull(world, ik, cfg):
    """From `close` the blade is hooked behind the toy: the tip can reach the retrieval area
    without touching the toy only by going round it, which is not P (paper Fig. 6: `close`
    does not afford P) unless the detour limit is loosened."""
    start = world.condition_state("close")
    x, y = cfg.conditions["close"].toy_xy
    area = cfg.scene.area_centre
    # into the area's north strip: the blade reaches the table only north of x = 0.47
    round_it = [
        (x + 0.04, y + 0.12, 0.03),
        (x - 0.06, y + 0.12, 0.03),
        (area[0] + 0.035, area[1], 0.03),
    ]
    r = rollout_of(
        world,
        world.run_trial(
            scripted().blade_path(ik, start.posture, round_it, tilt_deg=40.0, yaw_deg=45.0), start
        ),
    )
    assert np.linalg.norm(r.toy_displacement[:2]) < cfg.learning.pull.toy_tolerance
    assert detour(r.tip_path) > cfg.learning.pull.max_detour
    assert not PullTask(cfg).success(r)
    loose = load_config(overrides=["learning.pull.max_detour=0.5"])
    assert PullTask(loose).success(r)
    assert PullTask(cfg).cost(r) > PullTask(loose).cost(r)


@pytest.mark.sim
def test_an_event_skill_pushes_with_the_tool_and_a_drag_fails_its_event(world, ik, cfg):
    """N's cost (docs/model.md, Costs): a push north that ends with the tool at the toy earns the
    bonus; a push the wrong way (south) costs no more than a miss, so a skill whose event comes from
    some conditions only is not pushed to do nothing; a run that moves the toy further than
    `learning.event.push_limit` fails its event and costs at least the bonus plus what it goes
    beyond (an event skill is a push, not a retrieval), and one that ends with the tool away from
    the toy produces no event."""
    import dataclasses

    from tooluse_cli.mind.tasks import BONUS, seen_shift

    start = world.condition_state("close")
    xy = cfg.conditions["close"].toy_xy
    rs = {
        kind: rollout_of(
            world, world.run_trial(scripted().scripted_action(ik, start.posture, xy, kind), start)
        )
        for kind in ("N", "S", "miss")
    }
    north, south = seen_shift(rs["N"].change), seen_shift(rs["S"].change)
    assert 0.05 < north < 0.08 and south > 0.08  # the scripted N pushes ~6 cm, S drags ~10
    margin = cfg.learning.event.tool_margin
    # the tool's gap to the toy, on the blade's footprint (the default) as by the eye
    assert rs["N"].tool_gap <= margin < rs["miss"].tool_gap
    assert rs["N"].change.tool_gap <= margin < rs["miss"].change.tool_gap

    def task(c):
        return make_tasks(c, resolve_detectors(c, ["N"]))["N"]

    default, roomy = task(cfg), task(load_config(overrides=["learning.event.push_limit=0.08"]))
    assert roomy.success(rs["N"]) and roomy.cost(rs["N"]) < -BONUS
    # a miss moves nothing; with gap shaping it costs the gap beyond the margin, up to the cap
    cap = cfg.learning.event.gap_cap
    assert not roomy.success(rs["miss"]) and roomy.cost(rs["miss"]) == pytest.approx(cap)
    unshaped = task(
        load_config(
            overrides=["learning.event.push_limit=0.08", "learning.event.gap_shaping=false"]
        )
    )
    assert unshaped.cost(rs["miss"]) == 0.0
    assert roomy.cost(rs["S"]) == pytest.approx(BONUS + south - 0.08)
    # the default limit (5 cm) makes the same push a drag: no event, the bonus as a cost
    assert not default.success(rs["N"])
    assert default.cost(rs["N"]) == pytest.approx(BONUS + north - cfg.learning.event.push_limit)
    stiff = task(load_config(overrides=["learning.event.push_penalty=10"]))
    assert stiff.cost(rs["N"]) == pytest.approx(
        BONUS + 10 * (north - cfg.learning.event.push_limit)
    )
    # the same push ending with the tool 5 cm from the toy: no event, and no bonus
    away = dataclasses.replace(rs["N"], tool_gap=0.05)
    assert not roomy.success(away) and roomy.cost(away) > roomy.cost(rs["N"]) + BONUS
