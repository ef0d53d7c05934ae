"""The built-in IM-event classifier and its shaping score on synthetic changes (no rendering):
each direction, ties, T, the cap, and changes that cannot be read."""

import numpy as np
import pytest

from tooluse_change_events import TRANSLATION_SHARE, ChangeEventDetector, classify
from tooluse_cli.perception.change import ChangeObservation

JERK, CAP = 0.015, 0.025
EMPTY = np.zeros((2, 2), bool)


def change(
    east: float,
    north: float,
    *,
    distance: float = 10.0,
    residual: float = 0.0,
    changed: bool = True,
) -> ChangeObservation:
    """A change whose toy moved (east, north) metres on the table."""
    return ChangeObservation(
        EMPTY, EMPTY, distance, np.array([east, north]), np.array([east, north]), residual, changed
    )


def detector(name: str) -> ChangeEventDetector:
    return ChangeEventDetector(name, JERK, CAP)


@pytest.mark.parametrize(
    "east, north, expected",
    [
        (0.0, 0.03, "N"),
        (0.0, -0.03, "S"),
        (0.03, 0.0, "E"),
        (-0.03, 0.0, "W"),
        (0.01, 0.04, "N"),
        (-0.04, 0.02, "W"),
        (0.02, -0.021, "S"),
        (0.021, -0.02, "E"),
    ],
)
def test_each_direction_is_the_dominant_axis_of_the_shift(east, north, expected):
    assert classify(change(east, north), JERK) == expected
    assert [n for n in "NEWST" if detector(n).detect(change(east, north))] == [expected]


def test_a_tie_between_the_axes_is_north_or_south():
    assert classify(change(0.02, 0.02), JERK) == "N"
    assert classify(change(-0.02, -0.02), JERK) == "S"


def test_t_is_a_change_without_a_translation():
    assert classify(change(0.0, 0.5 * JERK), JERK) == "T"  # below the jerk shift
    assert classify(change(0.0, JERK), JERK) == "N"  # at it: a push
    big = 0.04
    assert (
        classify(change(0.0, big, residual=TRANSLATION_SHARE * 10.0 + 0.1), JERK) == "T"
    )  # tipped
    assert classify(change(0.0, big, residual=TRANSLATION_SHARE * 10.0), JERK) == "N"


@pytest.mark.parametrize("shift", [np.nan, np.inf, -np.inf])
def test_no_event_when_nothing_changed_or_the_shift_cannot_be_read(shift):
    assert classify(change(0.0, 0.03, changed=False), JERK) is None
    assert classify(change(shift, 0.03), JERK) is None
    assert classify(change(0.03, shift), JERK) is None
    assert all(detector(n).score(change(shift, 0.03)) == 0.0 for n in "NEWST")


def test_the_score_is_the_push_along_minus_half_across_each_up_to_the_cap():
    s = detector("S")
    assert s.score(change(0.0, -0.01)) == pytest.approx(0.01)
    assert s.score(change(0.004, -0.01)) == pytest.approx(0.01 - 0.002)
    assert s.score(change(0.0, -0.2)) == pytest.approx(CAP)  # a longer push earns no more
    assert s.score(change(0.2, -0.01)) == pytest.approx(
        0.01 - 0.5 * CAP
    )  # sideways counted up to the cap
    assert s.score(change(0.0, 0.2)) == pytest.approx(-CAP)  # the wrong way, capped too
    assert detector("E").score(change(0.01, 0.0)) == pytest.approx(0.01)
    assert detector("W").score(change(0.01, 0.0)) == pytest.approx(-0.01)
    assert detector("N").score(change(0.0, 0.01)) == pytest.approx(0.01)


def test_t_scores_change_without_displacement():
    t = detector("T")
    assert t.score(change(0.0, 0.0, distance=6.0)) == pytest.approx(0.03 * 0.5)
    assert t.score(change(0.0, 0.0, distance=60.0)) == pytest.approx(0.03)  # capped at 12 px
    assert t.score(change(0.0, JERK + 0.01, distance=12.0)) == pytest.approx(0.03 - 0.01)
    assert not t.moves_toy and all(detector(n).moves_toy for n in "NEWS")


class Outcome:
    """What an event skill's cost reads of a rollout: the change and the tool's gap."""

    def __init__(self, change, tool_gap):
        self.change, self.tool_gap = change, tool_gap


def s_task(**kw):
    from tooluse_cli.mind.tasks import EventTask

    return EventTask(
        "S", detector("S"), push_limit=0.05, holds=True, tool_margin=0.015, shaping_cap=CAP, **kw
    )


def test_gap_shaping_is_a_slope_towards_the_toy_whatever_happened():
    from tooluse_cli.mind.tasks import BONUS

    shaped, unshaped = s_task(gap_shaping=True, gap_cap=0.1), s_task(gap_shaping=False)
    nothing = change(0.0, 0.0, changed=False)
    costs = [shaped.cost(Outcome(nothing, g)) for g in (0.0, 0.015, 0.03, 0.06, 0.115, 0.3, np.inf)]
    assert costs == pytest.approx(
        [0.0, 0.0, 0.015, 0.045, 0.1, 0.1, 0.1]
    )  # beyond the margin, capped
    assert all(unshaped.cost(Outcome(nothing, g)) == 0.0 for g in (0.0, 0.06, np.inf))
    push = change(0.0, -0.02)  # S: 2 cm towards the robot
    at_toy, away = Outcome(push, 0.005), Outcome(push, 0.05)
    assert shaped.success(at_toy) and not shaped.success(away)
    assert shaped.cost(at_toy) == pytest.approx(-(0.02 + BONUS))
    assert shaped.cost(away) == pytest.approx(-0.02 + 0.035)  # the push's shaping, less the gap
    assert unshaped.cost(away) == 0.0  # the old rule: the shaping undone, floored at nothing
    drag = Outcome(change(0.0, -0.07), 0.0)  # beyond the push limit
    assert shaped.cost(drag) == unshaped.cost(drag) == pytest.approx(BONUS + 0.02)


def test_holding_names_the_events_that_end_at_the_toy():
    """`learning.event.holding` unset: the directional events hold and T does not; naming T
    makes a strike that leaves the tool away from the toy no event."""
    from tooluse_cli.config import load_config
    from tooluse_cli.mind.tasks import make_tasks

    detectors = {n: detector(n) for n in "NEWST"}
    default = make_tasks(load_config("paper"), detectors)
    assert [n for n in "NEWST" if default[n].holds] == list("NEWS")
    t_cfg = load_config("paper", overrides=['learning.event.holding=["T", "S"]'])
    t_too = make_tasks(t_cfg, detectors)
    assert [n for n in "NEWST" if t_too[n].holds] == ["S", "T"]
    strike = change(0.0, 0.0, distance=12.0)  # the toy jerked on the spot
    assert default["T"].success(Outcome(strike, 0.3))
    assert t_too["T"].success(Outcome(strike, 0.005))
    assert not t_too["T"].success(Outcome(strike, 0.3))
