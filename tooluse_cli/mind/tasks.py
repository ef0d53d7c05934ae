"""Tasks: what each skill is for, as a success test and a shaped cost of one rollout.

Event skills (N, E, W, S, T, or a plugin's) succeed when their detector fires; the cost is the
detector's `score` (shaping) if it has one. R and P are extrinsic: the experimenter's reward
for the toy (R) or the tool tip without the toy (P) inside the retrieval area.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tooluse_cli.config import Config
from tooluse_cli.protocols import EventDetector

EXTRINSIC = ("P", "R")


def in_area(cfg: Config, xy, margin: float = 0.0) -> bool:
    """Is the (x, y) of a point inside the retrieval area square (grown by `margin` m)?"""
    centre, half = np.asarray(cfg.scene.area_centre), cfg.scene.area_size / 2 + margin
    return bool(np.all(np.abs(np.asarray(xy)[:2] - centre) <= half))


def detour(path: np.ndarray) -> float:
    """The farthest a path (K, 3) strays, in the table plane, from the straight line between
    its first and last points (m)."""
    a, b = path[0, :2], path[-1, :2]
    u = (b - a) / max(float(np.linalg.norm(b - a)), 1e-9)
    v = path[:, :2] - a
    return float(np.abs(v[:, 0] * u[1] - v[:, 1] * u[0]).max())


def _area_distance(cfg: Config, xy) -> float:
    return float(np.linalg.norm(np.asarray(xy)[:2] - np.asarray(cfg.scene.area_centre)))


def seen_shift(change) -> float:
    """How far the toy moved on the table as the eye saw it (m): 0 when nothing changed, inf
    when it left the view."""
    return change.shift_distance if change.changed else 0.0


BONUS = 0.2  # an event skill's success bonus (against shaping of ~cm)


@dataclass(frozen=True)
class EventTask:
    """An IM event's skill. With `holds` (`learning.event.holding`; unset, a detector whose
    `moves_toy` is true: N, E, W, S) the skill ends with the tool at the toy (docs/model.md,
    Costs): a run produces its event only when it ends with the tool within `tool_margin` of
    the toy (`Rollout.tool_gap`) and the toy moved at most `push_limit`; with `side` (the
    world (x, y) direction the event moves the toy in, a detector's `direction`), only when
    the blade also ends on the side it pushed from (behind the toy's centre along that
    direction: S leaves the blade north of the toy, a hook by definition)."""

    name: str
    detector: EventDetector
    push_limit: float = np.inf  # learning.event.push_limit (m)
    push_penalty: float = 1.0  # learning.event.push_penalty (per m beyond the limit)
    holds: bool = False
    tool_margin: float = 0.015  # learning.event.tool_margin (m)
    shaping_cap: float = 0.025  # learning.event.shaping_cap (m)
    gap_shaping: bool = False  # learning.event.gap_shaping
    gap_cap: float = 0.1  # learning.event.gap_cap (m)
    side: tuple[float, float] | None = None  # learning.event.push_side: the push's direction
    span: float | None = None  # learning.event.push_span (m)

    def success(self, r) -> bool:
        if not self.detector.detect(r.change):
            return False
        return not self.holds or (
            r.tool_gap <= self.tool_margin
            and seen_shift(r.change) <= self.push_limit
            and self.pushed_from_behind(r)
        )

    def pushed_from_behind(self, r) -> bool:
        """Does the blade's centre end behind the toy's centre along the push, and, with `span`,
        the toy's centre within `span` of it across the push (no side: yes)?"""
        if self.side is None:
            return True
        side = np.asarray(self.side, float)
        blade = r.tip_end[:2] - r.end.toy.xyz[:2]
        across = abs(float(blade @ np.array([-side[1], side[0]])))
        return float(blade @ side) < 0.0 and (self.span is None or across <= self.span)

    def cost(self, r) -> float:
        score = getattr(self.detector, "score", None)
        shaping = float(score(r.change)) if score is not None else 0.01 * r.change.distance
        gap = 0.0  # what ending away from the toy costs
        if self.holds:
            shift = seen_shift(r.change)
            if shift > self.push_limit:  # a drag, not a push: the event fails, costing at least
                return BONUS + self.push_penalty * min(shift - self.push_limit, 0.1)  # the bonus
            beyond = max(0.0, r.tool_gap - self.tool_margin)
            if self.gap_shaping:  # whatever happened: a slope towards ending at the toy
                gap = min(beyond, self.gap_cap)
            else:  # only a push's shaping is undone, up to all of it
                shaping -= min(beyond, self.shaping_cap)
        # The success bonus outweighs extra shaping, so PI^BB prefers working from one more
        # condition over pushing further from one. No push or touch costs more than nothing
        # happening: the cost is a mean over conditions, and punishing a wrong move from a
        # condition the event does not come from made touching nothing anywhere PI^BB's best
        # (docs/model.md). The exceptions: the tool's gap to the toy, with gap shaping, and
        # moving the toy further than a push, whatever the event (an event skill is a push, not
        # a retrieval), which costs in proportion to what it goes beyond the limit.
        overshoot = max(0.0, min(seen_shift(r.change) - self.push_limit, 0.1))
        return min(0.0, -(shaping + BONUS * self.success(r))) + gap + self.push_penalty * overshoot


def toy_at_tip(cfg: Config, r) -> bool:
    """Did run `r` end with the toy at the tool tip, where R can retrieve it: the blade's centre
    behind the toy along R's pull (north of it), within `learning.extrinsic.tip_span` across and
    the tool's gap to the toy within `tip_gap` (the test R's practice ends after a skill pass;
    measured on the paper infants' ends: R followed 0.60 of those, 0.07 of the rest)."""
    X = cfg.learning.extrinsic
    blade = np.asarray(r.tip_end[:2]) - np.asarray(r.end.toy.xyz[:2])
    return bool(blade[0] > 0.0 and abs(blade[1]) <= X.tip_span and r.tool_gap <= X.tip_gap)


@dataclass(frozen=True)
class RetrieveTask:
    """R: the toy's centre brought into the retrieval area."""

    cfg: Config
    name: str = "R"

    def success(self, r) -> bool:
        return in_area(self.cfg, r.end.toy.xyz)

    def cost(self, r) -> float:
        return _area_distance(self.cfg, r.end.toy.xyz) - 0.1 * self.success(r)


@dataclass(frozen=True)
class PullTask:
    """P: the tool tip brought into the retrieval area "without the object" (paper Fig. 4):
    the toy stays where it was (moved less than `learning.pull.toy_tolerance`), and by a pull: the
    tool dragged in, not carried over (`learning.pull.max_lift`) or around
    (`learning.pull.max_detour`) things on its way."""

    cfg: Config
    name: str = "P"

    def _toy_moved(self, r) -> bool:
        return float(np.linalg.norm(r.toy_displacement[:2])) >= self.cfg.learning.pull.toy_tolerance

    def _lift(self, r) -> float:
        """How far the tip rose above where it started: a pull drags the tool, it does not
        carry it over things."""
        return max(0.0, float(r.tip_path[:, 2].max() - r.tip_path[0, 2]))

    def _excess(self, r) -> float:
        """How far the tip strayed beyond a pull: above its start (lift) and sideways of the
        straight way in (detour); 0 for a pull."""
        L = self.cfg.learning
        return max(0.0, self._lift(r) - L.pull.max_lift) + max(
            0.0, detour(r.tip_path) - L.pull.max_detour
        )

    def success(self, r) -> bool:
        return in_area(self.cfg, r.tip_end) and not self._toy_moved(r) and self._excess(r) == 0.0

    def cost(self, r) -> float:
        return (
            _area_distance(self.cfg, r.tip_end)
            - 0.1 * self.success(r)
            + 0.2 * self._toy_moved(r)
            + self._excess(r)
        )


def make_tasks(cfg: Config, detectors: dict) -> dict:
    L = cfg.learning
    tasks = {
        name: EventTask(
            name,
            det,
            L.event.push_limit,
            L.event.push_penalty,
            holds=bool(getattr(det, "moves_toy", False))
            if L.event.holding is None
            else name in L.event.holding,
            tool_margin=L.event.tool_margin,
            shaping_cap=L.event.shaping_cap,
            gap_shaping=L.event.gap_shaping,
            gap_cap=L.event.gap_cap,
            side=getattr(det, "direction", None) if L.event.push_side else None,
            span=L.event.push_span,
        )
        for name, det in detectors.items()
    }
    tasks["R"], tasks["P"] = RetrieveTask(cfg), PullTask(cfg)
    return tasks
