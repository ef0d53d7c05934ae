"""A skill's learning: its practice (the infant's streams and runs) tied to the search loop
(`search.search_skill`) with the optimiser `learning.search.optimiser`, and what the search
did kept as the skill's learning curves (`Practice.searches`)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from tooluse_cli import events
from tooluse_cli.motor.blade import scale_at_blade
from tooluse_cli.motor.subspace import shape_basis, subspace_sigma
from tooluse_cli.phases.free_play.search import Checks, Discovery, Plan, search_skill
from tooluse_cli.phases.rollouts import dmp_of, name_code, param_sigma
from tooluse_cli.plugins import CheckedOptimiser

if TYPE_CHECKING:
    from tooluse_cli.phases.free_play.practice import Practice


def learn(
    play: Practice,
    task,
    starts: list[np.ndarray],
    conditions: list[str],
    updates: int,
    attempt: int = 0,
    samples: int | None = None,
    primitive: str | None = None,
    demos: list[np.ndarray] = (),
) -> np.ndarray:
    """Search `task`'s parameters from the best of `starts` (`search_skill`), practised from
    `conditions` (as given, one entry a run of each sample), with the optimiser
    `learning.search.optimiser`. Each skill and attempt (a refocus is a new one) has its own
    streams, apart from other skills': the motor noise, the optimiser's, so two optimisers meet
    the same noise.
    primitive: the condition of an event skill's primitive (or the practice pool of R after a
    skill, Practice.add_pool), learned as PI^BB's authors run it
    (docs/model.md, Motor skills): on streams of its own, in `learning.search.shape_directions`'
    subspace, a sample moving the blade `learning.search.blade_cm`, with discovery where the
    chosen start's runs have not produced the event (first `demos`, the demonstrations) and the
    checks of its mean. Without (R and P): every parameter at the search's sigma, the final
    choice."""
    code, L, S = name_code(task.name), play.L, play.L.search
    own = primitive is not None
    key = (code, attempt, name_code(primitive)) if own else (code, attempt)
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

    def make_optimiser(x0, s):  # its answers checked: a plugin's NaN is one error line
        opt = factory.create(x0, s, play.stream(0x5EA, *key), k, play.cfg)
        return CheckedOptimiser(opt, factory, len(x0), k)

    basis = None
    if own and S.shape_directions:
        basis = shape_basis(L.dmp.n_basis, S.shape_directions)
    plan = Plan(
        starts,
        conditions,
        blade_sigma(play, sigma, primitive, basis, key) if own else sigma,
        updates,
        basis,
        fired=(lambda: hits[-1]) if own else None,
    )
    discovery = None
    if own and S.discover_updates:
        discovery = Discovery(S.discover_updates, sigma, S.discover_share, tuple(demos))
    theta, trace = search_skill(
        plan,
        make_optimiser,
        evaluate,
        L.final,
        discovery=discovery,
        checks=mean_checks(play, task, primitive, key, t0, spent) if own else None,
        on_update=lambda u: play.progress(
            events.SearchUpdate(task.name, u + 1, updates, play.trials)
        ),
    )
    record = {
        "attempt": attempt,
        "primitive": primitive,
        # practice runs of each sample: what weighs this curve's points in a focus's
        "runs": len(conditions) if own else None,
        "start_share": shares[0],
        "shares": shares[1:],
        "costs": trace.update_costs,
    }
    if own:
        # The curve of the mean: (trials this primitive had spent, its check's success share).
        curve = [(t, share) for t, (_, share) in zip(spent, trace.checks)]
        record |= {"mean_curve": curve, "discovered": trace.discovered, "stopped": trace.stopped}
        record |= {"demos": len(demos), "demonstrated": trace.demonstrated}
        record["trials"] = play.trials - t0
    play.searches.setdefault(task.name, []).append(record)
    return theta


def blade_sigma(play: Practice, sigma: np.ndarray, primitive: str, basis, key):
    """sigma(start): the search's sigma scaled to move the blade `learning.search.blade_cm` rms
    from the start's path at the primitive's posture (motor/blade.py; its own stream)."""
    dmp = dmp_of(play.cfg)
    target = play.L.search.blade_cm / 100.0
    posture = play.posture_of(primitive)

    def at(start: np.ndarray) -> np.ndarray:
        rng = play.stream(0xB1ADE, *key)
        per = subspace_sigma(basis, sigma) if basis is not None else sigma
        scale, _ = scale_at_blade(dmp, start, posture, per, target, rng, basis)
        return sigma * scale

    return at


def mean_checks(play: Practice, task, primitive: str, key, t0: int, spent: list) -> Checks:
    """The checks of a primitive's mean: `learning.search.check_runs` runs from its condition on
    fresh noise (its own stream, the same draws at every check, so that checks compare), every
    `check_every` updates, a check that reaches the threshold confirmed on as many runs again (a
    second stream). The trials spent before each check go into `spent` (the curve of the
    mean's x)."""
    S = play.L.search
    conds = [primitive] * S.check_runs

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

    threshold = play.L.competence.threshold
    return Checks(S.check_every, run, threshold, block(0xC4ECD), S.check_patience, S.stale)
