"""A skill's learning: its practice (the infant's streams and runs) tied to the search loop
(`search.search_skill`) with the optimiser `learning.search.optimiser`, and what the search
did kept as the skill's learning curves (`Practice.searches`)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from tooluse_cli import events
from tooluse_cli.motor.blade import scale_at_blade
from tooluse_cli.motor.subspace import shape_basis, subspace_sigma
from tooluse_cli.phases.free_play.search import Checks, Discovery, search_skill
from tooluse_cli.phases.rollouts import dmp_of, name_code, param_sigma

if TYPE_CHECKING:
    from tooluse_cli.phases.free_play.practice import Practice


def learn(
    play: Practice,
    task,
    starts: list[np.ndarray],
    conditions: list[str],
    updates: int,
    seen_in: list[str] | None = None,
    attempt: int = 0,
    samples: int | None = None,
    draw: tuple[list[str], int] | None = None,
    event: bool = False,
    primitive: str | None = None,
    demos: list[np.ndarray] = (),
    at: list[str] | None = None,
    blade_cm: float | None = None,
) -> np.ndarray:
    """Search `task`'s parameters from the best of `starts` (`search_skill`), with the
    optimiser `learning.search.optimiser`. Each skill and attempt (a refocus is a new one) has
    its own streams, apart from other skills': the motor noise, the optimiser's and the draw of
    practice starts, so two optimisers meet the same noise.
    seen_in: the condition each start was run from when it produced the event; the updates
    then practise the chosen start's condition `learning.focus.repeats` more times a sample.
    draw: (pool, k): each update practises `conditions` and k of `pool`.
    event: an event skill's focus, searched in `learning.search.shape_directions`' subspace
    where set (R and P, with twenty updates, search every parameter).
    primitive: the condition of an event skill's gated primitive (`learning.focus.gated`): its
    streams are its own, `conditions` are practised as given, and the settings of PI^BB as its
    authors run it apply (`learning.search.blade_cm`, `check_every`, `stale`, and
    `discover_updates` where the chosen start's practice runs have not produced the event,
    its first step `demos`, the demonstrations).
    at: such a primitive's practice starts (unset: [primitive], an event skill's condition;
    R's hooked primitive names several): its checks cycle them, its sigma is sized at the
    first's posture. blade_cm: its sigma at the blade (unset: `learning.search.blade_cm`; 0:
    the search's sigma, unscaled)."""
    code, L, S = name_code(task.name), play.L, play.L.search
    key = (code, attempt) if primitive is None else (code, attempt, name_code(primitive))
    noise = play.stream(0x5C1, *key)
    factory = play.optimiser()
    sigma = param_sigma(L, S.weight_sigma, S.goal_sigma)
    k = samples or S.samples
    shares: list[float] = []
    hits: list[np.ndarray] = []
    t0 = play.trials
    spent: list[int] = []  # the trials before each check of the mean

    def evaluate(thetas, conds, part):
        curve = shares if part == "search" else None
        # per-theta successes only where `fired` reads them (a primitive's search)
        return play.evaluate(
            task, thetas, conds, noise, part, curve, expand=not own, hits=hits if own else None
        )

    directions = S.shape_directions if event else None
    basis = shape_basis(L.dmp.n_basis, directions) if directions else None
    own = primitive is not None
    at = at or [primitive]
    cm = S.blade_cm if blade_cm is None else blade_cm
    posture = play.practice_states[at[0]].posture if own else None

    def make_optimiser(cfg):
        return lambda x0, s: factory.create(x0, s, play.stream(0x5EA, *key), k, cfg)

    theta, trace = search_skill(
        make_optimiser(play.cfg),
        evaluate,
        starts,
        conditions,
        sigma=blade_sigma(play, sigma, posture, basis, key, cm) if own and cm else sigma,
        basis=basis,
        updates=updates,
        candidates=L.final.candidates,
        repeats=L.final.repeats,
        focus=(seen_in, L.focus.repeats) if seen_in is not None else None,
        draw=(*draw, play.stream(0xD7A, *key)) if draw else None,
        patience=S.patience,
        incumbent=bool(S.incumbent),
        fired=(lambda: hits[-1]) if own else None,
        discovery=Discovery(
            S.discover_updates,
            sigma,
            S.discover_share or 0.2,
            S.refine_unfound is not False,
            tuple(demos),
            make_optimiser(discover_config(play.cfg)),
        )
        if own and S.discover_updates
        else None,
        checks=mean_checks(play, task, at, key, t0, spent) if own and S.check_every else None,
        stale=S.stale if own else None,
        on_update=lambda u: play.progress(
            events.SearchUpdate(task.name, u + 1, updates, play.trials)
        ),
    )
    record = {
        "attempt": attempt,
        "primitive": primitive,
        # practice runs of each sample: what weighs this curve's points in a focus's
        "runs": len(conditions) if primitive else None,
        "start_share": shares[0],
        "shares": shares[1:],
        "costs": trace.update_costs,
    }
    if own and (S.check_every or S.discover_updates or S.stale):
        # The curve of the mean: (trials this primitive had spent, its check's success share).
        curve = [(t, share) for t, (_, share) in zip(spent, trace.checks)]
        record |= {"mean_curve": curve, "discovered": trace.discovered, "stopped": trace.stopped}
        record |= {"demos": len(demos), "demonstrated": trace.demonstrated}
        record["trials"] = play.trials - t0
    play.searches.setdefault(task.name, []).append(record)
    return theta


def blade_sigma(play: Practice, sigma: np.ndarray, posture, basis, key, cm: float):
    """sigma(start): the search's sigma scaled to move the blade `cm` rms
    from the start's path at the primitive's posture (motor/blade.py; its own stream)."""
    dmp = dmp_of(play.cfg)
    target = cm / 100.0

    def at(start: np.ndarray) -> np.ndarray:
        rng = play.stream(0xB1ADE, *key)
        per = subspace_sigma(basis, sigma) if basis is not None else sigma
        scale, _ = scale_at_blade(dmp, start, posture, per, target, rng, basis)
        return sigma * scale

    return at


def mean_checks(play: Practice, task, at: list[str], key, t0: int, spent: list) -> Checks:
    """The checks of a primitive's mean: `learning.search.check_runs` runs (default 10) from its
    practice starts `at` in turn, on fresh noise (its own stream, the same draws at every
    check, so that checks compare), every `check_every` updates; with `check_confirm`, a check
    that reaches the threshold is confirmed on as many runs again (a second stream). The trials
    spent before each check go into `spent` (the curve of the mean's x)."""
    S = play.L.search
    conds = [at[i % len(at)] for i in range(S.check_runs or 10)]

    def block(stream: int):
        def run(theta: np.ndarray) -> float:
            share: list[float] = []
            rng = play.stream(stream, *key)  # the same draws every check: checks compare
            play.evaluate(task, theta[None], conds, rng, "check", share, expand=False)
            return share[0]

        return run

    first = block(0xC4ECC)

    def run(theta: np.ndarray) -> float:
        spent.append(play.trials - t0)
        return first(theta)

    stops = S.check_stops is None or S.check_stops
    threshold = play.L.competence.threshold if stops else np.inf
    confirm = block(0xC4ECD) if S.check_confirm else None
    return Checks(S.check_every, run, threshold, confirm, S.check_patience if stops else None)


def discover_config(cfg):
    """The config discovery's optimiser is made with: PI^BB weighted by
    `learning.pibb.discover_weighting` where set (a wide search for a sparse event, against
    refinement's narrow one), else `cfg` itself."""
    pibb = cfg.learning.pibb
    if pibb.discover_weighting is None:
        return cfg
    pibb = pibb.model_copy(update={"weighting": pibb.discover_weighting})
    return cfg.model_copy(update={"learning": cfg.learning.model_copy(update={"pibb": pibb})})
