"""Free play's skill search: `learn` ties a skill's practice (its streams, its runs) to the
loop; the loop (`search_skill`), apart from what a trial is, makes the start choice, the
optimiser's updates and the final choice (docs/model.md, Motor skills).

The loop knows parameter vectors and costs. `learn` hands it `evaluate(thetas, conditions,
part) -> costs`: each theta's mean cost over practice runs from `conditions` (a list that may
name one several times), `part` naming what the trials are for ("search": the start choice and
the updates; "final": the candidates' repeats). The optimiser comes from a factory
(motor/optimisers.py, or a plugin's) with its own random stream, so two optimisers learning one
skill meet the same motor noise."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Callable

import numpy as np

from tooluse_cli import events
from tooluse_cli.motor import Plateau
from tooluse_cli.motor.subspace import shape_basis, subspace_sigma
from tooluse_cli.phases.rollouts import name_code, param_sigma

if TYPE_CHECKING:
    from tooluse_cli.phases.free_play.practice import Practice

Evaluate = Callable[[np.ndarray, list[str], str], np.ndarray]


@dataclass
class SearchTrace:
    """What one search did: the mean cost of each update's samples (the learning curve) and
    the parameter vectors evaluated with their costs."""

    start_cost: float = np.inf
    update_costs: list[float] = field(default_factory=list)
    evaluated: list[tuple[float, np.ndarray]] = field(default_factory=list)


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
    streams are its own, and `conditions` are practised as given."""
    code, L = name_code(task.name), play.L
    key = (code, attempt) if primitive is None else (code, attempt, name_code(primitive))
    noise = play.stream(0x5C1, *key)
    factory = play.optimiser()
    sigma = param_sigma(L, L.search.weight_sigma, L.search.goal_sigma)
    k = samples or L.search.samples
    shares: list[float] = []

    def evaluate(thetas, conds, part):
        curve = shares if part == "search" else None
        return play.evaluate(task, thetas, conds, noise, part, curve, expand=primitive is None)

    directions = L.search.shape_directions if event else None
    theta, trace = search_skill(
        lambda x0, s: factory.create(x0, s, play.stream(0x5EA, *key), k, play.cfg),
        evaluate,
        starts,
        conditions,
        sigma=sigma,
        basis=shape_basis(L.dmp.n_basis, directions) if directions else None,
        updates=updates,
        candidates=L.final.candidates,
        repeats=L.final.repeats,
        focus=(seen_in, L.focus.repeats) if seen_in is not None else None,
        draw=(*draw, play.stream(0xD7A, *key)) if draw else None,
        patience=L.search.patience,
        on_update=lambda u: play.progress(
            events.SearchUpdate(task.name, u + 1, updates, play.trials)
        ),
    )
    play.searches.setdefault(task.name, []).append(
        {
            "attempt": attempt,
            "primitive": primitive,
            # practice runs of each sample: what weighs this curve's points in a focus's
            "runs": len(conditions) if primitive else None,
            "start_share": shares[0],
            "shares": shares[1:],
            "costs": trace.update_costs,
        }
    )
    return theta


def search_skill(
    make_optimiser: Callable[[np.ndarray, np.ndarray], object],
    evaluate: Evaluate,
    starts: list[np.ndarray],
    conditions: list[str],
    *,
    sigma: np.ndarray,
    updates: int,
    candidates: int,
    repeats: int,
    focus: tuple[list[str], int] | None = None,
    draw: tuple[list[str], int, np.random.Generator] | None = None,
    patience: int | None = None,
    basis: np.ndarray | None = None,
    on_update: Callable[[int], None] = lambda u: None,
) -> tuple[np.ndarray, SearchTrace]:
    """Search a skill's parameters from the best of `starts`; -> (the parameters kept, trace).

    make_optimiser(x0, sigma): the optimiser, started from the chosen start with per-parameter
    exploration noise `sigma`; with `basis` (B, motor/subspace.py) it searches z, theta =
    start + B z, from z = 0 with each direction's share of `sigma`.
    focus: (the condition each start produced its event in, k): the updates practise the chosen
    start's condition k more times per sample.
    draw: (pool, k, rng): each update practises `conditions` and k of `pool`, drawn from rng (the
    start and the final choice are judged on all of them).
    patience: stop once the samples' mean cost has not fallen for that many updates.
    candidates, repeats: the final choice (`choose`)."""
    pool, k_drawn, draw_rng = draw or ([], 0, None)
    fixed, judged = list(conditions), list(conditions) + list(pool)
    trace = SearchTrace()
    start_costs = evaluate(np.array(starts), judged, "search")
    k = int(np.argmin(start_costs))
    trace.start_cost = float(start_costs[k])
    if focus is not None:
        seen_in, extra = focus
        judged = [seen_in[k]] * extra + judged
        fixed = [seen_in[k]] * extra + fixed
    origin = np.asarray(starts[k], float)
    trace.evaluated.append((trace.start_cost, origin))
    if basis is None:
        to_theta = lambda x: np.asarray(x, float)  # noqa: E731
        opt = make_optimiser(origin, sigma)
    else:
        to_theta = lambda z: origin + np.asarray(z, float) @ basis.T  # noqa: E731
        opt = make_optimiser(np.zeros(basis.shape[1]), subspace_sigma(basis, sigma))
    plateau = Plateau(patience)
    for u in range(updates):
        on_update(u)
        thetas = to_theta(opt.ask())
        practised = (
            judged
            if draw is None
            else fixed + [pool[i] for i in sorted(draw_rng.choice(len(pool), k_drawn, False))]
        )
        costs = np.asarray(evaluate(thetas, practised, "search"), float)
        opt.tell(costs)
        trace.update_costs.append(float(costs.mean()))
        trace.evaluated += [(float(c), th.copy()) for c, th in zip(costs, thetas)]
        if plateau.stalled(float(costs.mean())):  # the samples' mean cost stopped falling
            break
    theta = choose(evaluate, trace.evaluated, to_theta(opt.mean), judged, candidates, repeats)
    return theta, trace


def choose(
    evaluate: Evaluate,
    evaluated: list[tuple[float, np.ndarray]],
    mean: np.ndarray,
    conditions: list[str],
    candidates: int,
    repeats: int,
) -> np.ndarray:
    """The skill kept. Each evaluated theta was run once per condition with motor noise, so
    the cheapest of them is partly the luckiest; the `candidates` cheapest and the optimiser's
    mean are run `repeats` more times and the cheapest on these fresh runs is kept (0
    candidates: the cheapest evaluated, unchecked). Each repeat is one evaluation of every
    candidate, so with common noise the candidates of a repeat meet the same draws."""
    ranked = [theta for _, theta in sorted(evaluated, key=lambda item: item[0])]
    if candidates == 0:
        return ranked[0]
    kept = np.array(ranked[:candidates] + [np.asarray(mean, float)])
    costs = np.mean([evaluate(kept, conditions, "final") for _ in range(repeats)], axis=0)
    return kept[int(np.argmin(costs))].copy()
