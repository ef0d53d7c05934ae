"""Rendered cameras: the right eye (full scene), the eye without arm and rake (for change
images, as the paper takes them with the arm out of the scene) and an overview camera.

Each view is its own small diagram; a picture copies a `WorldState` in and renders (VTK, works
headless). Nothing here steps physics.
"""

from __future__ import annotations

from collections import OrderedDict

import numpy as np
from pydrake.geometry import (
    ClippingRange,
    ColorRenderCamera,
    DepthRange,
    DepthRenderCamera,
    RenderCameraCore,
)
from pydrake.math import RigidTransform
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.sensors import CameraInfo, RgbdSensor

from tooluse_cli.config import Config
from tooluse_cli.perception.geometry import eye_fov_y
from tooluse_cli.sim.scene import RENDERER, add_renderer, add_scene, look_at


class _View:
    def __init__(
        self, cfg: Config, *, robot: bool, size: tuple[int, int], fov_y: float, eye, target
    ):
        builder = DiagramBuilder()
        self.scene = add_scene(builder, cfg, robot=robot, time_step=0.0)
        add_renderer(self.scene.scene_graph)
        w, h = size
        core = RenderCameraCore(
            RENDERER, CameraInfo(w, h, fov_y), ClippingRange(0.02, 5.0), RigidTransform()
        )
        sensor = builder.AddSystem(
            RgbdSensor(
                self.scene.scene_graph.world_frame_id(),
                look_at(eye, target),
                ColorRenderCamera(core, False),
                DepthRenderCamera(core, DepthRange(0.03, 4.0)),
            )
        )
        builder.Connect(
            self.scene.scene_graph.get_query_output_port(), sensor.query_object_input_port()
        )
        self.diagram = builder.Build()
        self.context = self.diagram.CreateDefaultContext()
        self._plant_context = self.scene.plant.GetMyMutableContextFromRoot(self.context)
        self._sensor_context = sensor.GetMyContextFromRoot(self.context)
        self._port = sensor.color_image_output_port()

    def render(self, state) -> np.ndarray:
        plant, pc = self.scene.plant, self._plant_context
        if self.scene.arm is not None:
            plant.SetPositions(pc, self.scene.arm, state.posture)
        plant.SetFreeBodyPose(pc, self.scene.toy, state.toy.as_transform())
        rgba = self._port.Eval(self._sensor_context).data
        return np.array(rgba[:, :, :3], dtype=np.uint8)


class Cameras:
    """Lazily built views, so a process that never asks for a picture never builds a renderer.

    The eye and change views remember their last `CACHE_SIZE` pictures by exact state: nearly
    every free-play trial starts from one of the four conditions, and a lab step often starts
    where the worker's last one ended, so a before-picture is usually one already rendered
    (the renderer is deterministic, so a remembered picture is the picture). Pictures are
    read-only arrays."""

    CACHE_SIZE = 16

    def __init__(self, cfg: Config):
        self.cfg = cfg
        self._views: dict[str, _View] = {}
        self._cache: OrderedDict[tuple, np.ndarray] = OrderedDict()
        self.renders = 0  # pictures actually rendered (the rest came from the cache)

    def _view(self, name: str) -> _View:
        if name not in self._views:
            c = self.cfg.camera
            fov = eye_fov_y(c)
            specs = {
                "eye": dict(
                    robot=True, size=(c.width, c.height), fov_y=fov, eye=c.eye, target=c.look_at
                ),
                "change": dict(
                    robot=False, size=(c.width, c.height), fov_y=fov, eye=c.eye, target=c.look_at
                ),
                "overview": dict(
                    robot=True,
                    size=(c.overview_width, c.overview_height),
                    fov_y=np.deg2rad(50),
                    eye=c.overview_eye,
                    target=c.overview_look_at,
                ),
            }
            self._views[name] = _View(self.cfg, **specs[name])
        return self._views[name]

    def _remembered(self, name: str, state) -> np.ndarray:
        view = self._view(name)
        # A view without the arm (change) shows the same picture whatever the posture.
        key = (
            name,
            np.asarray(state.toy.xyz, float).tobytes(),
            np.asarray(state.toy.quat_wxyz, float).tobytes(),
            np.asarray(state.posture, float).tobytes() if view.scene.arm is not None else b"",
        )
        img = self._cache.get(key)
        if img is None:
            img = view.render(state)
            img.flags.writeable = False
            self.renders += 1
            self._cache[key] = img
            if len(self._cache) > self.CACHE_SIZE:
                self._cache.popitem(last=False)
        else:
            self._cache.move_to_end(key)
        return img

    def eye(self, state) -> np.ndarray:
        """The right eye's view of the whole scene."""
        return self._remembered("eye", state)

    def change(self, state) -> np.ndarray:
        """The right eye's view with arm and rake out of the scene (the arm does not matter)."""
        return self._remembered("change", state)

    def film_frame(self, state) -> np.ndarray:
        """The eye's view, not remembered (a replay's many frames would push out the pictures
        free play reuses)."""
        return self._view("eye").render(state)

    def overview(self, state) -> np.ndarray:
        return self._view("overview").render(state)
