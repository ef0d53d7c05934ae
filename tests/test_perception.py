"""Perception on rendered images: masks, abstraction, change distance and the event classes."""

import numpy as np
import pytest

from tests.test_physics import outcomes  # noqa: F401  (shared module fixture)
from tooluse_change_events import classify
from tooluse_cli.perception.change import observe_change
from tooluse_cli.perception.filters import abstraction, colour_masks

pytestmark = pytest.mark.sim  # every test here runs Drake or the CLI (tests/conftest.py)


def test_eye_view_masks_find_toy_tip_and_area(world, cfg):
    for name in cfg.conditions:
        masks = colour_masks(world.cameras.eye(world.condition_state(name)), cfg.perception)
        counts = masks.counts()
        assert counts["toy"] > 30 and counts["area"] > 30, (name, counts)
        assert counts["tip"] > 20, (name, counts)


def test_change_view_has_no_robot(world, cfg):
    state = world.condition_state("far_side")
    masks = colour_masks(world.cameras.change(state), cfg.perception)
    assert masks.tip.sum() == 0 and masks.toy.sum() > 30


def test_abstraction_is_a_small_two_channel_image(world, cfg):
    state = world.condition_state("close")
    a = abstraction(world.cameras.eye(state), world.cameras.change(state), cfg.perception)
    assert a.shape == (2, *cfg.perception.abstraction_shape)
    assert 0 < a[0].sum() and 0 < a[1].sum() and a.max() <= 1.0


def test_the_arm_does_not_hide_the_toy_from_the_abstraction(world, cfg):
    """A toy in the retrieval area under the arm at its `close` posture: the eye sees less than
    half of it, the abstraction's toy channel all of it (perception.toy_view = "change")."""
    from tooluse_cli.bodies.state import WorldState, toy_rest_pose

    posture = world.condition_state("close").posture
    under_arm = WorldState(posture, toy_rest_pose((0.46, -0.25)))  # where a drag leaves it
    eye, change = world.cameras.eye(under_arm), world.cameras.change(under_arm)
    seen = abstraction(eye, change, cfg.perception)[0].sum()
    as_eye = abstraction(eye, change, cfg.perception.model_copy(update={"toy_view": "eye"}))[
        0
    ].sum()
    free = abstraction(change, change, cfg.perception)[0].sum()
    assert seen == pytest.approx(free)
    assert as_eye < 0.6 * free


@pytest.mark.parametrize("kind", ["N", "E", "W", "S", "T"])
def test_scripted_actions_are_classified(outcomes, cfg, world, kind):  # noqa: F811
    out = outcomes[kind]
    change = observe_change(
        out.images.change_before,
        out.images.change_after,
        cfg.perception,
        cfg.camera,
        world.scene.toy_height,
    )
    assert classify(change, cfg.perception.jerk_shift) == kind


def test_no_change_no_event(outcomes, cfg, world):  # noqa: F811
    out = outcomes["miss"]
    change = observe_change(
        out.images.change_before,
        out.images.change_after,
        cfg.perception,
        cfg.camera,
        world.scene.toy_height,
    )
    assert not change.changed and classify(change, cfg.perception.jerk_shift) is None


def test_change_distance_is_euclidean_on_masks(world, cfg):
    img = world.cameras.change(world.condition_state("close"))
    same = observe_change(img, img, cfg.perception, cfg.camera, 0.05)
    assert same.distance == 0.0 and not same.changed
    blank = img.copy()
    blank[colour_masks(img, cfg.perception).toy] = (200, 200, 200)
    gone = observe_change(img, blank, cfg.perception, cfg.camera, 0.05)
    assert gone.distance == pytest.approx(np.sqrt(colour_masks(img, cfg.perception).toy.sum()))
    assert classify(gone, cfg.perception.jerk_shift) is None  # the toy left the view


def test_a_remembered_picture_is_the_rendered_one(cfg):
    """The camera cache renders a state once: what it returns again equals a fresh render, an
    other posture is a new eye picture but the same change picture (no arm in it)."""
    from tooluse_cli.bodies.state import WorldState, condition_state
    from tooluse_cli.sim.camera import Cameras

    cams, fresh = Cameras(cfg), Cameras(cfg)
    close = condition_state(cfg, "close")
    first = cams.eye(close)
    again = cams.eye(close)
    assert cams.renders == 1 and again is first and not again.flags.writeable
    assert np.array_equal(again, fresh.eye(close))
    moved = WorldState(close.posture + 0.1, close.toy)
    assert not np.array_equal(cams.eye(moved), first) and cams.renders == 2
    cams.change(close)
    cams.change(moved)
    assert cams.renders == 3
    assert np.array_equal(cams.change(moved), fresh.change(close))
