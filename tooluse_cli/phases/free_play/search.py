"""Free play's skill-search loop, apart from what a trial is: the start choice, discovery, the
optimiser's updates with the checks of its mean, and the final choice (docs/model.md, Motor
skills).

The loop knows parameter vectors and costs. `learn.learn` hands it `evaluate(thetas,
conditions, part) -> costs`: each theta's mean cost over practice runs from `conditions` (a
list that may name one several times), `part` naming what the trials are for ("search": the
start choice and the updates; "discover": discovery's updates; "final": the candidates'
repeats), and `fired()`: the share of each theta's runs in the last evaluation that produced
the skill's event. The optimiser comes from a factory (motor/optimisers.py, or a plugin's) with
its own random stream, so two optimisers learning one skill meet the same motor noise."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from tooluse_cli.motor.subspace import subspace_sigma

Evaluate = Callable[[np.ndarray, list[str], str], np.ndarray]


@dataclass
class SearchTrace:
    """What one search did: the mean cost of each update's samples (the learning curve), the
    parameter vectors evaluated with their costs, the update at which discovery found the event
    (None: not run or not found; 0: the start had produced it), the checks of the mean
    ([(update, success share)]) and why the search stopped."""

    start_cost: float = np.inf
    update_costs: list[float] = field(default_factory=list)
    evaluated: list[tuple[float, np.ndarray]] = field(default_factory=list)
    discovered: int | None = None
    checks: list[tuple[int, float]] = field(default_factory=list)
    checked: list[np.ndarray] = field(default_factory=list)  # the theta of each check
    stopped: str = "updates"
    demonstrated: bool = False  # discovery found the event with a demonstration


@dataclass(frozen=True)
class Plan:
    """What a search refines: the best of `starts` (parameter vectors), practised from
    `conditions` (one entry a run of each sample) for at most `updates` updates, with exploration
    noise `sigma` (per parameter, or `sigma(start)`: sized where the search starts); with
    `basis` (B, motor/subspace.py) in the subspace theta = start + B z, from z = 0 with each
    direction's share of the sigma. `fired()`, an event skill's: the share of each theta's runs
    in the last evaluation that produced the event."""

    starts: list[np.ndarray]
    conditions: list[str]
    sigma: np.ndarray | Callable[[np.ndarray], np.ndarray]
    updates: int
    basis: np.ndarray | None = None
    fired: Callable[[], np.ndarray] | None = None


@dataclass(frozen=True)
class Discovery:
    """Discovery before refinement, where the start has not produced the event: first `demos`
    (the cheapest of them that produces the event on the start's runs is refined), then up to
    `updates` updates of a search with `sigma` (the wide one), until its mean produces the
    event in `share` of a check's fresh runs (the mean is then refined). A discovery that found
    nothing ends the search: the start is kept (refining a start that never produced the event
    never found it, docs/model.md)."""

    updates: int
    sigma: np.ndarray
    share: float = 0.2
    demos: tuple[np.ndarray, ...] = ()


@dataclass(frozen=True)
class Checks:
    """The mean checked every `every` updates (and at the start) by `run(theta) -> success
    share` on fresh runs, the same draws every check; a check that reaches `threshold` counts
    the mean of its share and `confirm`'s (as `run`, on as many other fresh runs), so a search
    stops on evidence, not on one lucky block of runs. The search stops once a check reaches the
    threshold, once `patience` checks of the refinement in a row have not beaten its best (the
    mean has stopped climbing), or once no sample has produced the event for `stale` updates;
    it keeps the best checked (`kept_by_checks`)."""

    every: int
    run: Callable[[np.ndarray], float]
    threshold: float
    confirm: Callable[[np.ndarray], float] | None = None
    patience: int | None = None
    stale: int | None = None


def search_skill(
    plan: Plan,
    make_optimiser: Callable[[np.ndarray, np.ndarray], object],
    evaluate: Evaluate,
    final,
    *,
    discovery: Discovery | None = None,
    checks: Checks | None = None,
    on_update: Callable[[int], None] = lambda u: None,
) -> tuple[np.ndarray, SearchTrace]:
    """Refine a skill's parameters from the best of the plan's starts, discovering the event
    first where the start has not produced it, until the checks stop it; -> (the parameters
    kept, trace). make_optimiser(x0, sigma): the optimiser, started at x0 with exploration noise
    sigma (its first sample is its mean, the incumbent). With `checks`, the skill kept is the
    best checked mean; without (R and P), the final choice (`choose`, `final`'s candidates and
    repeats) among the cheapest evaluated, the optimiser's mean and the start."""
    conditions, basis, fired = list(plan.conditions), plan.basis, plan.fired
    trace = SearchTrace()
    start_costs = evaluate(np.array(plan.starts), conditions, "search")
    k = int(np.argmin(start_costs))
    trace.start_cost = float(start_costs[k])
    start = np.asarray(plan.starts[k], float)
    trace.evaluated.append((trace.start_cost, start))
    origin = start
    if fired is not None and fired()[k] > 0:
        trace.discovered = 0
    elif discovery is not None:
        assert fired is not None and checks is not None, "discovery needs the event and checks"
        origin = discover(
            make_optimiser, evaluate, fired, start, conditions, basis, discovery, trace, checks
        )
    sigma = plan.sigma(origin) if callable(plan.sigma) else plan.sigma
    to_theta, opt = _optimiser(make_optimiser, origin, sigma, basis)
    if checks is not None and not (trace.discovered and trace.checks):  # else just checked
        check(trace, checks, 0, origin)
    updates = plan.updates
    if discovery is not None and trace.discovered is None:
        updates, trace.stopped = 0, "undiscovered"
    quiet, flat = 0, _Flat(checks, len(trace.checks))
    for u in range(updates):
        if checks is not None and trace.checks[-1][1] >= checks.threshold:
            trace.stopped = "competent"
            break
        if flat.stalled(trace):
            trace.stopped = "flat"
            break
        on_update(u)
        thetas = to_theta(opt.ask())
        costs = np.asarray(evaluate(thetas, conditions, "search"), float)
        opt.tell(costs)
        trace.update_costs.append(float(costs.mean()))
        trace.evaluated += [(float(c), th.copy()) for c, th in zip(costs, thetas)]
        if checks is not None and (u + 1) % checks.every == 0:
            check(trace, checks, u + 1, to_theta(opt.mean))
        quiet = 0 if fired is None or fired().max() > 0 else quiet + 1
        if checks is not None and checks.stale is not None and quiet >= checks.stale:
            trace.stopped = "stale"
            break
    if checks is None:
        mean = to_theta(opt.mean)
        theta = choose(
            evaluate, trace.evaluated, mean, conditions, final.candidates, final.repeats, [start]
        )
        return theta, trace
    if trace.stopped == "updates" and trace.checks[-1][1] >= checks.threshold:
        trace.stopped = "competent"
    return kept_by_checks(trace).copy(), trace  # the best of the checks, all on the same draws


class _Flat:
    """Whether the refinement's checks (those from index `first` on) have not beaten their
    best for `checks.patience` checks in a row."""

    def __init__(self, checks: Checks | None, first: int):
        self.patience = checks.patience if checks is not None else None
        self.first = max(first - 1, 0)  # the check refinement starts from counts as its first

    def stalled(self, trace: SearchTrace) -> bool:
        if self.patience is None:
            return False
        shares = [share for _, share in trace.checks[self.first :]]
        best = int(np.argmax(shares))  # the first of equals: a tie has not beaten it
        return len(shares) - 1 - best >= self.patience


def kept_by_checks(trace: SearchTrace) -> np.ndarray:
    """With checks, the skill kept is the checked mean (or start) with the highest success share,
    the latest of equals: the checks run every candidate on the same fresh draws, so it is never
    worse there than the start, and the final choice by cost (which the gap shapes) cannot undo
    a check's verdict on the event."""
    best = max(range(len(trace.checks)), key=lambda i: (trace.checks[i][1], i))
    return trace.checked[best]


def check(trace: SearchTrace, checks: Checks, update: int, theta: np.ndarray) -> float:
    """Check `theta` (a mean, or the start) and keep the check in the trace; -> its share."""
    share = checks.run(theta)
    if checks.confirm is not None and share >= checks.threshold:
        share = (share + checks.confirm(theta)) / 2
    trace.checks.append((update, share))
    trace.checked.append(np.asarray(theta, float).copy())
    return share


def _optimiser(make_optimiser, origin: np.ndarray, sigma: np.ndarray, basis):
    """(theta of the optimiser's coordinates, the optimiser) around `origin`."""
    if basis is None:
        return (lambda x: np.asarray(x, float)), make_optimiser(origin, sigma)
    opt = make_optimiser(np.zeros(basis.shape[1]), subspace_sigma(basis, sigma))
    return (lambda z: origin + np.asarray(z, float) @ basis.T), opt


def discover(
    make_optimiser,
    evaluate: Evaluate,
    fired: Callable[[], np.ndarray],
    start: np.ndarray,
    conditions: list[str],
    basis,
    discovery: Discovery,
    trace: SearchTrace,
    checks: Checks,
) -> np.ndarray:
    """The wide search from `start` until it has found the event (`Discovery`); -> where
    refinement starts: the demonstration that produced the event (`trace.discovered` 0) or the
    mean that passed its check (its update); `start` when discovery found nothing."""
    if discovery.demos:
        _, hit = _tried(evaluate, fired, np.array(discovery.demos), conditions, trace)
        if hit is not None:
            trace.discovered, trace.demonstrated = 0, True
            return hit
    to_theta, opt = _optimiser(make_optimiser, start, discovery.sigma, basis)
    for u in range(discovery.updates):
        costs, _ = _tried(evaluate, fired, to_theta(opt.ask()), conditions, trace)
        opt.tell(costs)
        if (u + 1) % checks.every == 0:
            mean = to_theta(opt.mean)
            share = check(trace, checks, -(u + 1), mean)  # discovery's: negative updates
            if share >= discovery.share:
                trace.discovered = u + 1
                return mean
    return start


def _tried(evaluate: Evaluate, fired, thetas: np.ndarray, conditions, trace: SearchTrace):
    """Discovery's run of `thetas`, kept in the trace; -> (their costs, the cheapest of those
    that produced the event, or None)."""
    costs = np.asarray(evaluate(thetas, conditions, "discover"), float)
    hits = np.asarray(fired())
    trace.evaluated += [(float(c), th.copy()) for c, th in zip(costs, thetas)]
    if hits.max() <= 0:
        return costs, None
    produced = np.flatnonzero(hits > 0)
    return costs, thetas[produced[np.argmin(costs[produced])]].copy()


def choose(
    evaluate: Evaluate,
    evaluated: list[tuple[float, np.ndarray]],
    mean: np.ndarray,
    conditions: list[str],
    candidates: int,
    repeats: int,
    others: list[np.ndarray] = (),
) -> np.ndarray:
    """The skill kept. Each evaluated theta was run once per condition with motor noise, so
    the cheapest of them is partly the luckiest; the `candidates` cheapest, the optimiser's
    mean and `others` (R's and P's start) are run `repeats` more times and the
    cheapest on these fresh runs is kept (0 candidates: the cheapest evaluated, unchecked).
    Each repeat is one evaluation of every candidate, so with common noise the candidates of a
    repeat meet the same draws."""
    ranked = [theta for _, theta in sorted(evaluated, key=lambda item: item[0])]
    if candidates == 0:
        return ranked[0]
    kept = np.array(ranked[:candidates] + [np.asarray(mean, float), *others])
    costs = np.mean([evaluate(kept, conditions, "final") for _ in range(repeats)], axis=0)
    return kept[int(np.argmin(costs))].copy()
