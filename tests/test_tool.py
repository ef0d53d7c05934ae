"""The blade's footprint gap to the toy (bodies/tool.py), on geometry known by construction."""

import numpy as np
import pytest

from tooluse_cli.bodies.modelgen import TOY_HEIGHT, TOY_RADIUS
from tooluse_cli.bodies.tool import blade_corners, footprint_gap
from tooluse_cli.config import load_config

CLOSE = np.deg2rad(load_config().conditions["close"].posture_deg)


def footprint():
    c = blade_corners(CLOSE)
    return c, c[:, :2].min(0), c[:, :2].max(0)


def test_the_blade_box_has_the_models_size():
    c = blade_corners(CLOSE)
    edges = {round(float(np.linalg.norm(c[i] - c[j])), 4) for i in range(8) for j in range(i)}
    assert {0.012, 0.03, 0.1} <= edges  # BLADE_SIZE: along the stick, height, across
    assert max(edges) == pytest.approx(np.linalg.norm([0.012, 0.03, 0.1]), abs=1e-4)  # the diagonal


def test_a_toy_under_or_against_the_footprint_has_no_gap():
    c, lo, hi = footprint()
    middle = np.r_[(lo + hi) / 2, TOY_HEIGHT / 2]
    assert footprint_gap(CLOSE, middle) == 0.0


@pytest.mark.parametrize("away", [0.01, 0.03, 0.1])
def test_beside_the_footprint_the_gap_is_the_distance_less_the_radius(away):
    c, lo, hi = footprint()
    # straight out from the footprint's west-most corner, along +y (its bounding box's side)
    corner = c[np.argmax(c[:, 1])]
    toy = np.r_[corner[0], corner[1] + TOY_RADIUS + away, TOY_HEIGHT / 2]
    assert footprint_gap(CLOSE, toy) == pytest.approx(away, abs=1e-9)


def test_a_blade_above_the_toy_is_as_far_as_it_is_above_its_top():
    c, lo, hi = footprint()
    bottom = c[:, 2].min()
    toy = np.r_[(lo + hi) / 2, bottom - 0.02 - TOY_HEIGHT / 2]  # the toy's top 2 cm below the blade
    assert footprint_gap(CLOSE, toy) == pytest.approx(0.02, abs=1e-9)
