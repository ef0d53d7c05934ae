"""A skill's motor primitives gated by where it starts (a mixture of DMPs;
docs/model.md, Motor skills and R and P).

One DMP goes from wherever it starts to one goal, its weights bending the path relative to the
start, so one parameter vector serves distant starts badly. R practises from two kinds of start,
`close` and the hooked starts a hooking skill leaves, and one DMP for both only traded one for
the other; an event skill must produce its event from four initial postures (the paper's Fig. 5
shows "four sets of trajectories related to different initial postures"). So such a skill keeps
one DMP per kind of start, and an execution runs the one whose practice start posture is nearest
the arm's current posture. The lab, the store and the plugins still see one skill.

A primitive may instead be keyed by what the eye sees (`views`): where the toy lies against the
blade. R's primitive for the moved toy (`learning.retrieve.moved_with = "moved"`) runs when the
eye sees the toy beside the blade as at one of its practice starts; a state a hook leaves, whose
arm posture may be as near, still goes to the primitive of the blade behind the toy."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class GatedPrimitives:
    """postures (m, 7): the practice starts; thetas (m, P): the DMP each start practised (a row
    per start: starts that practised one DMP repeat it). views (m, 2), optional: for a start
    whose primitive is keyed by the eye, the toy's place against the blade there (the eye's
    toy-from-tip offset on the table, m; `perception.geometry.toy_from_tip`), NaN for a start
    keyed by posture; `radius` (m): how near a seen offset must be to a keyed start's."""

    postures: np.ndarray
    thetas: np.ndarray
    views: np.ndarray | None = None
    radius: float = 0.0

    @property
    def needs_view(self) -> bool:
        """Does choosing a primitive need the eye's view of the start?"""
        return self.views is not None and bool(np.isfinite(self.views).any())

    def at(self, posture, view=None) -> np.ndarray:
        """The parameters for a start (the primitive of practice start `index`)."""
        return self.thetas[self.index(posture, view)]

    def index(self, posture, view=None) -> int:
        """The practice start whose primitive runs from a start: with a `view` (the eye's
        toy-from-tip offset, or None when the eye sees no toy or no tip) within `radius` of an
        eye-keyed start's, the nearest such; else the start keyed by posture whose posture is
        nearest `posture` (joint space, rad; the first on a tie)."""
        keyed = (
            np.isfinite(self.views).all(axis=1)
            if self.views is not None
            else np.zeros(len(self.postures), bool)
        )
        if view is not None and keyed.any():
            off = np.linalg.norm(self.views - np.asarray(view, float), axis=1)
            seen = np.where(keyed, off, np.inf)
            if seen.min() <= self.radius:
                return int(np.argmin(seen))
        d = np.linalg.norm(self.postures - np.asarray(posture, float), axis=1)
        if not keyed.all():
            d = np.where(keyed, np.inf, d)
        return int(np.argmin(d))

    @classmethod
    def of(cls, practised: list[tuple], radius: float = 0.0) -> "GatedPrimitives":
        """From (practice start posture, the DMP it practised[, the eye's view keying it])
        tuples, one a practice start (a view of None: keyed by posture)."""
        views = [p[2] if len(p) > 2 else None for p in practised]
        keyed = any(v is not None for v in views)
        return cls(
            np.array([np.asarray(p[0], float) for p in practised]),
            np.array([np.asarray(p[1], float) for p in practised]),
            np.array([np.full(2, np.nan) if v is None else np.asarray(v, float) for v in views])
            if keyed
            else None,
            float(radius) if keyed else 0.0,
        )

    @property
    def primitives(self) -> int:
        return len(np.unique(self.thetas, axis=0))


def parameters_at(parameters, posture, view=None) -> np.ndarray:
    """A skill's DMP parameters for a start: `parameters` itself, or for gated primitives the
    one the gate picks (by posture, and by the eye's `view` where the gate is keyed by it)."""
    return parameters.at(posture, view) if isinstance(parameters, GatedPrimitives) else parameters
