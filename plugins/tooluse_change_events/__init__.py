"""Built-in IM-event detectors: a change of the toy's image classified as N, E, W, S or T.

The shift of the toy's image, back-projected onto the table, gives the direction: N/S away
from / towards the robot, E/W to its right / left. T ("jerk on the spot", a hit from the top):
the image changed but not by a translation, either because the shift is tiny or because the toy
tipped or wobbled. Registered
through the `tooluse` entry-point group like any third-party plugin.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tooluse_cli import hookimpl
from tooluse_cli.perception.change import ChangeObservation

__version__ = "0.1.0"
EVENT_CLASSES = ("N", "E", "W", "S", "T")
# A change counts as a translation when the shift explains at least this share of it.
TRANSLATION_SHARE = 0.5


def classify(change: ChangeObservation, jerk_shift: float) -> str | None:
    """The event class of a change, or None when nothing changed (or the toy left the view).
    jerk_shift: table-plane shift (m) below which a change is a jerk on the spot."""
    if not change.changed or not np.all(np.isfinite(change.shift_m)):
        return None
    if change.shift_distance < jerk_shift or change.residual > TRANSLATION_SHARE * change.distance:
        return "T"
    east, north = change.shift_m
    if abs(north) >= abs(east):
        return "N" if north > 0 else "S"
    return "E" if east > 0 else "W"


@dataclass(frozen=True)
class ChangeEventDetector:
    """Detects one event class; the skill it drives carries the same name."""

    name: str
    jerk_shift: float
    shaping_cap: float = 0.025  # m: see `score`

    @property
    def description(self) -> str:
        return {
            "N": "toy moved away from the robot",
            "S": "toy moved towards the robot",
            "E": "toy moved to the robot's right",
            "W": "toy moved to the robot's left",
            "T": "toy jerked on the spot (hit from the top)",
        }[self.name]

    @property
    def moves_toy(self) -> bool:
        """N, E, W, S move the toy with the tool: their skill must end with the tool at the toy
        (mind/tasks.EventTask). T is a touch that leaves the toy on the spot."""
        return self.name != "T"

    @property
    def direction(self) -> tuple[float, float] | None:
        """The world (x, y) direction the event moves the toy in (+x North, away from the
        robot; -y East): a push must come from behind it (mind/tasks.EventTask). None for T."""
        return {"N": (1.0, 0.0), "S": (-1.0, 0.0), "E": (0.0, -1.0), "W": (0.0, 1.0)}.get(self.name)

    def detect(self, change: ChangeObservation) -> bool:
        return classify(change, self.jerk_shift) == self.name

    def score(self, change: ChangeObservation) -> float:
        """Shaping for learning the skill (higher is better, ~metres): the toy's shift along
        this direction minus half the sideways shift, each counted up to `shaping_cap`
        (`learning.event.shaping_cap`: a push, not a drag to the area); for T, change without
        displacement."""
        if not change.changed or not np.all(np.isfinite(change.shift_m)):
            return 0.0
        east, north = change.shift_m
        if self.name == "T":
            return 0.03 * min(change.distance / 12.0, 1.0) - max(
                0.0, change.shift_distance - self.jerk_shift
            )
        along, across = {
            "N": (north, east),
            "S": (-north, east),
            "E": (east, north),
            "W": (-east, north),
        }[self.name]
        cap = self.shaping_cap
        return float(np.clip(along, -cap, cap) - 0.5 * min(abs(across), cap))


@hookimpl
def tooluse_event_detectors(config):
    return [
        ChangeEventDetector(name, config.perception.jerk_shift, config.learning.event.shaping_cap)
        for name in EVENT_CLASSES
    ]
