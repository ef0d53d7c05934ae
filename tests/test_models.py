"""The SDF models: in sync with their generator, kinematically equal to iCub's DH chain."""

import numpy as np
import pytest

from tooluse_cli.bodies import kinematics as kin
from tooluse_cli.bodies import modelgen
from tooluse_cli.sim.assets import models_dir


def test_committed_models_are_what_the_generator_writes():
    for name, make in modelgen.GENERATED.items():
        assert (models_dir() / name).read_text() == make(), f"{name} is stale: run modelgen"


def test_home_posture_matches_the_published_reach():
    # docs/model.md, Frames and robot: at home the hand is ~0.19 m in front of the root, 0.24 m
    # right, 0.10 m below.
    p = kin.forward_kinematics(kin.Q_HOME)[-1][:3, 3]  # root frame: x back, y right, z up
    np.testing.assert_allclose([-p[0], p[1], p[2]], [0.19, 0.24, -0.10], atol=0.01)


@pytest.mark.sim
def test_drake_model_equals_dh_chain(world):
    plant = world.scene.plant
    ctx = plant.CreateDefaultContext()
    rake = world.scene.tip_frame.body().body_frame()
    rng = np.random.default_rng(3)
    for _ in range(25):
        q = rng.uniform(kin.Q_MIN, kin.Q_MAX)
        plant.SetPositions(ctx, world.scene.arm, q)
        X_drake = rake.CalcPoseInWorld(ctx).GetAsMatrix4()
        np.testing.assert_allclose(X_drake, kin.rake_in_world(q), atol=1e-6)


@pytest.mark.sim
def test_joint_limits_are_table_i(world):
    plant = world.scene.plant
    for i, name in enumerate(kin.JOINT_NAMES):
        joint = plant.GetJointByName(name, world.scene.arm)
        assert abs(np.rad2deg(joint.position_lower_limits()[0]) - kin.TABLE_I_MIN_DEG[i]) < 1e-6
        assert abs(np.rad2deg(joint.position_upper_limits()[0]) - kin.TABLE_I_MAX_DEG[i]) < 1e-6


def test_bare_hand_never_reaches_the_toy(cfg):
    """Sample Table I densely; every point of the hand box stays clear of every condition's toy."""
    hx, hy, hz = modelgen.HAND_BOX
    centre = np.array([float(v) for v in modelgen.HAND_BOX_CENTRE.split()[:3]])
    g = np.stack(np.meshgrid(*[np.linspace(-0.5, 0.5, 5)] * 3, indexing="ij"), -1).reshape(-1, 3)
    box_points = np.c_[centre + g * [hx, hy, hz], np.ones(len(g))].T  # hand frame
    X_W_root = kin.root_in_world()
    rng = np.random.default_rng(0)
    closest = np.inf
    toys = {tuple(c.toy_xy) for c in cfg.conditions.values()}
    for q in rng.uniform(kin.Q_MIN, kin.Q_MAX, size=(4000, 7)):
        pts = (X_W_root @ kin.forward_kinematics(q)[-1] @ box_points)[:3]
        for tx, ty in toys:
            radial = np.hypot(pts[0] - tx, pts[1] - ty) - modelgen.TOY_RADIUS
            closest = min(closest, radial.min())
    assert closest > 0.05, f"the bare hand came within {closest:.3f} m of the toy"


@pytest.mark.sim
def test_toy_height_constant_is_the_models(world):
    assert world.scene.toy_height == modelgen.TOY_HEIGHT
