"""A skill's motor primitives gated by where it starts (a mixture of DMPs;
docs/model.md, Motor skills and R and P).

One DMP goes from wherever it starts to one goal, its weights bending the path relative to the
start, so one parameter vector serves distant starts badly. R practises from two kinds of start,
`close` and the hooked starts a hooking skill leaves, and one DMP for both only traded one for
the other; an event skill must produce its event from four initial postures (the paper's Fig. 5
shows "four sets of trajectories related to different initial postures"). So such a skill keeps
one DMP per kind of start, and an execution runs the one whose practice start posture is nearest
the arm's current posture. R also keeps a primitive after each event skill X whose ends leave
the toy at the tool tip (`after`, practised from those ends): it runs when X left the state, the
posture gate otherwise (docs/model.md, R and P). The lab, the store and the plugins still see one
skill."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class GatedPrimitives:
    """postures (m, 7): the practice starts; thetas (m, P): the DMP each start practised (a row
    per start: starts that practised one DMP repeat it); after {skill X: gated primitives}: what
    runs when X left the state (R after X: a DMP for X's ends from each condition, a row for
    each end, so the one whose practice end is nearest the arm's posture runs)."""

    postures: np.ndarray
    thetas: np.ndarray
    after: dict[str, "GatedPrimitives"] = field(default_factory=dict)

    def at(self, posture, after: str | None = None) -> np.ndarray:
        """The parameters for a start left by skill `after` (None: an initial condition): the
        primitives after it, where there are some, else these, each gated by `index`."""
        gate = self.after.get(after, self) if after is not None else self
        return gate.thetas[gate.index(posture)]

    def index(self, posture) -> int:
        """The practice start whose primitive runs from a start: the one whose posture is
        nearest `posture` (joint space, rad; the first on a tie)."""
        d = np.linalg.norm(self.postures - np.asarray(posture, float), axis=1)
        return int(np.argmin(d))

    @classmethod
    def of(cls, practised: list[tuple], after: dict | None = None) -> "GatedPrimitives":
        """From (practice start posture, the DMP it practised) pairs, one a practice start, and
        {skill: such pairs} after skills."""
        return cls(
            np.array([np.asarray(posture, float) for posture, _ in practised]),
            np.array([np.asarray(theta, float) for _, theta in practised]),
            {x: cls.of(pairs) for x, pairs in sorted((after or {}).items()) if pairs},
        )

    def restricted(self, skills) -> "GatedPrimitives":
        """The gate of an infant with only `skills`: the primitives after the others dropped."""
        keep = set(skills)
        after = {x: gate for x, gate in self.after.items() if x in keep}
        return GatedPrimitives(self.postures, self.thetas, after)

    @property
    def primitives(self) -> int:
        return len(np.unique(self.thetas, axis=0))


def parameters_at(parameters, posture, after: str | None = None) -> np.ndarray:
    """A skill's DMP parameters for a start left by skill `after` (None: an initial condition):
    `parameters` itself, or for gated primitives the one the gate picks."""
    if isinstance(parameters, GatedPrimitives):
        return parameters.at(posture, after)
    return parameters
