"""The extrinsic skills, learned after exploration from rewards the experimenter gives: R,
retrieving the toy at the tool tip, and P, pulling the tool in; R's primitives gated by the start
(docs/model.md, Free play)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from tooluse_cli import events
from tooluse_cli.errors import ConfigError
from tooluse_cli.motor import GatedPrimitives
from tooluse_cli.motor.blade import demonstration
from tooluse_cli.phases.free_play.learn import learn
from tooluse_cli.phases.rollouts import dmp_of, name_code, start_view

if TYPE_CHECKING:
    from tooluse_cli.phases.free_play.practice import Practice


def learn_extrinsic(play: Practice, explored, name: str):
    """R's or P's parameters, after exploration (`explored`: its `extrinsic_start` and
    `explored`). R is rewarded with the toy at the tool tip: from `close` and from where other
    skills leave the tool (the hooked and moved starts: R retrieves what is at the tool,
    wherever it is); P, pulling the tool in, when the tool is away from the toy (the far
    conditions), as the paper's young infants do. Each starts from the most robust of the best
    random actions of exploration (not from event skills, so that R and P are the same whichever
    IM events an infant has)."""
    starts = [theta for *_, theta in explored.extrinsic_start[name]]
    if not starts:
        starts = [play.random_action(play.stream(0xE57, name_code(name)))[0]]
    play.progress(events.Focus(name, explored.explored, play.trials))
    if name == "R":
        return learn_retrieve(play, starts)
    far = [c for c in play.states if c != "close"]
    runs, primitive = as_primitive(play, name, far, far)
    return learn(
        play,
        play.tasks[name],
        starts,
        runs,
        extrinsic_updates(play),
        samples=play.L.extrinsic.samples,
        **primitive,
    )


def extrinsic_updates(play: Practice) -> int:
    """R's and P's most PI^BB updates: `learning.extrinsic.updates`, or with
    `learning.extrinsic.as_primitives` an event primitive's budget, `learning.search.updates`."""
    L = play.L
    return L.search.updates if L.extrinsic.as_primitives else L.extrinsic.updates


def as_primitive(play: Practice, name: str, conditions: list[str], at: list[str], demos=()):
    """-> (the practice runs of R's or P's primitive `name` from `conditions`, what else
    `learn` takes): with `learning.extrinsic.as_primitives`, learned as an event primitive is
    (its own streams, checks from its practice starts `at`, sigma at the blade
    `learning.extrinsic.blade_cm`, discovery that first tries `demos`), a single start run
    `learning.practice.single_condition_repeats` times a sample as the other way runs it;
    without, (conditions, {})."""
    L = play.L
    if not L.extrinsic.as_primitives:
        return conditions, {}
    repeats = L.practice.single_condition_repeats if len(conditions) == 1 else 1
    own = {"primitive": name, "at": at, "demos": list(demos), "blade_cm": L.extrinsic.blade_cm}
    return conditions * repeats, own


def retrieve_demos(play: Practice, at: list[str], learned: dict[str, np.ndarray]) -> list:
    """R's `close` primitive shown from the posture of `at`'s first start (motor/blade.py's
    demonstration, as an event primitive is shown another's), with
    `learning.search.discover_demo`: where discovery looks first."""
    if not (play.L.search.discover_demo and "close" in learned):
        return []
    y0, via = play.practice_states[at[0]].posture, play.states["close"].posture
    return [demonstration(dmp_of(play.cfg), y0, via, learned["close"])]


def retrieve_conditions(play: Practice) -> list[str]:
    """The starts R practises from, one entry per run of each sample (one DMP for all)."""
    if not play.L.retrieve.from_hooked:
        return ["close"]
    return ["close"] * play.L.retrieve.close_weight + list(play.cfg.hooked_starts)


def learn_retrieve(play: Practice, starts: list[np.ndarray]):
    """R's parameters: with `learning.retrieve.gated`, one DMP practised from `close`, one from
    the hooked starts (`learning.retrieve.hooked_per_update` of them each update) and, with
    `learning.retrieve.moved_per_update`, the moved starts (that many of them each update, by
    the primitive `moved_with` names), gated by the start (motor/gated.py; each on its own
    stream; a primitive of the moved starts' own, with `view_radius`, by where the eye sees the
    toy against the blade); else one DMP for `close` and the hooked starts."""
    task, L, cfg = play.tasks["R"], play.L, play.cfg
    if not (L.retrieve.gated and L.retrieve.from_hooked):
        return learn(
            play,
            task,
            starts,
            retrieve_conditions(play),
            L.extrinsic.updates,
            samples=L.extrinsic.samples,
        )
    # Each primitive: (its fixed practice starts, the pool it draws k starts from each update).
    hooked, kh = list(cfg.hooked_starts), L.retrieve.hooked_per_update
    kinds = {
        "close": (["close"], [], 0),
        "hooked": (hooked, [], 0) if kh is None or kh >= len(hooked) else ([], hooked, kh),
    }
    moved, k = L.retrieve.moved_from or list(cfg.moved_starts), L.retrieve.moved_per_update
    where = L.retrieve.moved_with
    if k and where == "moved":  # its own primitive: all its starts an update, or k drawn
        kinds["moved"] = (moved, [], 0) if k >= len(moved) else ([], moved, k)
    elif k:
        fixed, pool, drawn = kinds[where]
        kinds[where] = (fixed, pool + moved, drawn + k)
    own = L.retrieve.moved_updates
    learned: dict[str, np.ndarray] = {}
    for i, (kind, (fixed, pool, k)) in enumerate(kinds.items()):
        demos = retrieve_demos(play, fixed + pool, learned) if kind != "close" else []
        runs, primitive = as_primitive(play, kind, fixed, fixed + pool, demos)
        learned[kind] = learn(
            play,
            task,
            starts,
            runs,
            own if kind == "moved" and own is not None else extrinsic_updates(play),
            attempt=i,
            samples=L.extrinsic.samples,
            draw=(pool, k) if pool else None,
            **primitive,
        )
    primitives = list(learned.values())
    # The moved primitive keyed by the eye's view of its starts (with `view_radius`).
    radius = L.retrieve.view_radius if "moved" in kinds else None
    seen = start_views(play, moved) if radius else {}
    return GatedPrimitives.of(
        [
            (play.practice_states[c].posture, theta, seen.get(c) if kind == "moved" else None)
            for theta, (kind, (fixed, pool, _)) in zip(primitives, kinds.items())
            for c in fixed + pool
        ],
        radius=radius or 0.0,
    )


def start_views(play: Practice, names: list[str]) -> dict[str, np.ndarray]:
    """The eye's view of practice starts: where the toy lies against the tool tip there
    (phases/rollouts.eye_view; rendered in the workers, no trial run)."""
    views = play.ex.map(start_view, [play.practice_states[c] for c in names])
    missing = [c for c, v in zip(names, views) if v is None]
    if missing:
        raise ConfigError(
            f"config: the eye sees no toy or no tool tip at moved start {', '.join(missing)}: "
            "`learning.retrieve.view_radius` cannot key R's moved primitive there"
        )
    return dict(zip(names, views))
