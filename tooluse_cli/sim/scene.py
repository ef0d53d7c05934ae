"""Builds the Drake scene: table, toy, retrieval area and (optionally) the arm holding the rake.

The physics diagram has no camera (a camera costs every step); images come from separate render
scenes whose positions are copied in only when a picture is needed (pixel-identical, cheaper).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.geometry import (
    Box,
    CollisionFilterDeclaration,
    GeometrySet,
    MakeRenderEngineVtk,
    RenderEngineVtkParams,
    SceneGraph,
)
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlant, MultibodyPlantConfig
from pydrake.multibody.tree import Frame, ModelInstanceIndex, PdControllerGains, RigidBody
from pydrake.systems.framework import DiagramBuilder

from tooluse_cli.bodies import kinematics as kin
from tooluse_cli.config import Config
from tooluse_cli.perception.geometry import look_at_rotation
from tooluse_cli.sim.assets import models_dir

AREA_RGBA = np.array([0.05, 0.15, 0.85, 1.0])
RENDERER = "vtk"


@dataclass
class SceneHandles:
    plant: MultibodyPlant
    scene_graph: SceneGraph
    toy: RigidBody
    arm: ModelInstanceIndex | None
    rake: ModelInstanceIndex | None
    tip_frame: Frame | None  # at the blade centre
    toy_height: float


def add_scene(
    builder: DiagramBuilder, cfg: Config, *, robot: bool, time_step: float | None = None
) -> SceneHandles:
    """Add plant + scene graph to `builder` and finalize the plant."""
    pc = cfg.physics
    plant_config = MultibodyPlantConfig(
        time_step=pc.time_step if time_step is None else time_step,
        contact_model=pc.contact_model,
        discrete_contact_approximation=pc.discrete_solver,
        # Sampled output ports make every step compute the contact results and reaction
        # forces for outputs nothing here reads (~0.95x a trial's time without; bit-identical
        # states, benchmarks/README.md). Unsampled, a port is computed when it is read.
        use_sampled_output_ports=False,
    )
    plant, scene_graph = AddMultibodyPlant(plant_config, builder)
    parser = make_parser(plant)
    table = parser.AddModels(url="package://tooluse/table.sdf")[0]
    toy_instance = parser.AddModels(url="package://tooluse/toy.sdf")[0]
    toy = plant.GetBodyByName("toy", toy_instance)
    half = cfg.scene.area_size / 2
    plant.RegisterVisualGeometry(
        plant.world_body(),
        RigidTransform([*cfg.scene.area_centre, 0.0005]),
        Box(2 * half, 2 * half, 0.001),
        "retrieval_area",
        AREA_RGBA,
    )
    arm = rake = tip = None
    if robot:
        arm, rake = add_arm_with_rake(plant, parser)
        tip = plant.GetFrameByName("tip", rake)
        # The robot's own gravity compensation: the PD actuators only track the trajectory.
        plant.set_gravity_enabled(arm, False)
        plant.set_gravity_enabled(rake, False)
        # (actuator indices per model instance exist only after Finalize: look up by name)
        for i, name in enumerate(kin.JOINT_NAMES):
            actuator = plant.get_mutable_joint_actuator(
                plant.GetJointActuatorByName(name, arm).index()
            )
            actuator.set_controller_gains(PdControllerGains(p=pc.kp[i], d=pc.kd[i]))
    plant.Finalize()
    _filter_toy_body_vs_table(plant, scene_graph, toy, table)
    inspector = scene_graph.model_inspector()
    shape = inspector.GetShape(plant.GetCollisionGeometriesForBody(toy)[0])
    return SceneHandles(plant, scene_graph, toy, arm, rake, tip, float(shape.length()))


def make_parser(plant: MultibodyPlant) -> Parser:
    parser = Parser(plant)
    parser.package_map().Add("tooluse", str(models_dir()))
    return parser


def add_arm_with_rake(plant: MultibodyPlant, parser: Parser):
    """The arm welded at iCub's root pose, the rake welded to its palm: (arm, rake) instances."""
    arm = parser.AddModels(url="package://tooluse/icub_right_arm.sdf")[0]
    rake = parser.AddModels(url="package://tooluse/rake.sdf")[0]
    plant.WeldFrames(
        plant.world_frame(), plant.GetFrameByName("root", arm), RigidTransform(kin.root_in_world())
    )
    plant.WeldFrames(
        plant.GetFrameByName("hand", arm),
        plant.GetFrameByName("rake", rake),
        RigidTransform(kin.rake_mount()),
    )
    return arm, rake


def _filter_toy_body_vs_table(plant, scene_graph, toy, table) -> None:
    """A flat cylinder on a box gets one jittering contact point: let rim spheres carry it."""
    inspector = scene_graph.model_inspector()
    body = [
        g for g in plant.GetCollisionGeometriesForBody(toy) if inspector.GetName(g).endswith("body")
    ]
    top = plant.GetCollisionGeometriesForBody(plant.GetBodyByName("top", table))
    scene_graph.collision_filter_manager().Apply(
        CollisionFilterDeclaration().ExcludeBetween(GeometrySet(body), GeometrySet(top))
    )


def look_at(eye, target) -> RigidTransform:
    """Camera pose X_WC (Drake camera: +z forward, +x right, +y down) looking from eye at target."""
    return RigidTransform(RotationMatrix(look_at_rotation(eye, target)), np.asarray(eye, float))


def add_renderer(scene_graph: SceneGraph) -> None:
    params = RenderEngineVtkParams()
    params.default_clear_color = [0.92, 0.93, 0.95]
    scene_graph.AddRenderer(RENDERER, MakeRenderEngineVtk(params))
