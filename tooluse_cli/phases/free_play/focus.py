"""The event focus: what free play does when a detector signals a novel event. An event skill
is one primitive per initial posture (motor/gated.py); the event produced from a posture makes
the infant focus on that posture's primitive, learned from the actions that produced it
(`focus_posture`), checked, and settled once competent or after
`learning.competence.refocus_limit` further focuses; the event is inhibited once every
posture's primitive is settled (docs/model.md, Free play)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from tooluse_cli import events
from tooluse_cli.motor import GatedPrimitives
from tooluse_cli.motor.blade import demonstration
from tooluse_cli.phases.free_play.competence import competence, competence_score
from tooluse_cli.phases.free_play.learn import learn
from tooluse_cli.phases.rollouts import dmp_of

if TYPE_CHECKING:
    from tooluse_cli.phases.free_play.practice import Practice


class EventFocus:
    """The focuses of one infant's event skills. A detected event that is still novel from a
    posture makes the infant focus on that posture's primitive once the event has occurred
    there `learning.focus.starts` times (1: at its first occurrence): PI^BB learns it from the
    best of the kept primitive and the actions that produced the event (its own posture's and
    the others'). The primitive is settled once it produces the event reliably there
    (`learning.competence.threshold`) or after `learning.competence.refocus_limit` further
    focuses; a posture never seen producing the event is learned once, after exploration.

    What it keeps: `learned` {event: (the gated primitives, trial first seen, competence or
    None)}, `producers` {event: [(trial, theta, condition)]}, `inhibited`, `focuses` (each
    focus's check rates by condition), `primitives` {event: {condition: (theta, its check
    rate)}}, `tries` (each primitive's focuses so far), `settled` {event: conditions} and
    `ends` {event: {condition: the end states of the kept primitive's check with the toy at the
    tool tip}} (where R after the skill practises, extrinsic.py)."""

    def __init__(self, play: Practice):
        self.play, self.L = play, play.L
        self.learned: dict[str, tuple[np.ndarray, int, float | None]] = {}
        self.producers: dict[str, list[tuple[int, np.ndarray, str]]] = {}
        self.inhibited: set[str] = set()
        self.focuses: dict[str, list[dict[str, float]]] = {}
        self.primitives: dict[str, dict[str, tuple[np.ndarray, float]]] = {}
        self.tries: dict[str, dict[str, int]] = {}
        self.settled: dict[str, set[str]] = {}
        self.ends: dict[str, dict[str, list]] = {}

    def novel(self, name: str, c: str) -> bool:
        """Is event `name`, produced from condition `c`, novel (does it make the infant focus)?
        Until c's primitive is settled."""
        return c not in self.settled.get(name, set())

    def produced(self, name: str, trial: int, theta: np.ndarray, c: str) -> float | None:
        """A novel event `name` produced at `trial` by `theta` from `c`: focus on c's primitive
        if its time has come; -> the competence measured (None when no focus ran or none was
        measured)."""
        if name not in self.producers:
            self.play.progress(events.Focus(name, trial, self.play.trials))
        self.producers.setdefault(name, []).append((trial, theta, c))
        own = [t for t, _, where in self.producers[name] if where == c]
        return self.focus_posture(name, c) if len(own) >= self.L.focus.starts else None

    def learn_the_rest(self) -> None:
        """After exploration: each posture whose primitive was never focused on (the event never
        produced from there often enough), learned once from the actions there are."""
        for name in self.producers:
            for c in self.play.states:
                if c not in self.primitives.get(name, {}):
                    self.focus_posture(name, c)

    def focus_posture(self, name: str, c: str) -> float | None:
        """A focus of c's primitive: the event produced from c, c's primitive is searched from
        the best of the one kept for c and the actions that produced the event (from c first,
        then from elsewhere; where none was from c, discovery first tries the primitives kept
        elsewhere that produce it, shown from c), on c's runs, and checked from c alone; it is
        settled once competent or out of refocuses, and the event inhibited once every
        posture's is. -> the event skill's competence (`learning.competence.over`, over the
        primitives kept)."""
        play, L = self.play, self.L
        task, kept = play.tasks[name], self.primitives.setdefault(name, {})
        tries, settled = self.tries.setdefault(name, {}), self.settled.setdefault(name, set())
        attempt = tries.get(c, 0)
        producers = self.producers[name]
        own = [th for _, th, where in producers if where == c]
        others = [th for _, th, where in producers if where != c]
        starts = ([kept[c][0]] if c in kept else []) + own + others
        # discovery's first step: the working primitives, shown from c
        working = {d: th for d, (th, rate) in kept.items() if rate > 0 and d != c}
        demos = self.demonstrations(c, working)
        theta = self.search_primitive(task, c, starts, bool(own), attempt, demos)
        tries[c] = attempt + 1
        if L.competence.refocus_limit == 0:  # nothing to decide: no runs spent on it
            kept[c], best = (theta, np.nan), None
            settled.add(c)
        else:
            gate = self.kept_gate({**kept, c: (theta, 0.0)})
            tips: dict[str, list] = {}
            rate = competence(play, task, gate, attempt, [c], tips)[c]
            if c not in kept or rate > kept[c][1]:
                kept[c] = (theta, rate)
                self.ends.setdefault(name, {})[c] = tips.get(c, [])
            limit, threshold = L.competence.refocus_limit, L.competence.threshold
            if kept[c][1] >= threshold or tries[c] > limit or not own:
                settled.add(c)
            now = {d: kept[d][1] if d in kept else 0.0 for d in play.states}
            best = competence_score(L, now)
            self.focuses.setdefault(name, []).append(now)
        self.learned[name] = (self.kept_gate(kept), producers[0][0], best)
        if settled >= set(play.states):
            self.inhibited.add(name)
        return best

    def search_primitive(self, task, c: str, starts: list, own: bool, attempt: int, demos=()):
        """c's primitive searched on c's runs alone: one a sample, and `learning.focus.repeats`
        more where an action produced the event from c (`own`). -> its parameters."""
        runs = [c] * (1 + (self.L.focus.repeats if own else 0))
        return learn(
            self.play,
            task,
            starts,
            runs,
            self.L.search.updates,
            attempt=attempt,
            primitive=c,
            demos=demos,
        )

    def demonstrations(self, c: str, primitives: dict[str, np.ndarray]) -> list:
        """The event's `primitives` of other conditions, each shown from c's posture in one
        movement (motor/blade.demonstration): where c's discovery looks first."""
        states = self.play.states
        return [
            demonstration(dmp_of(self.play.cfg), states[c].posture, states[d].posture, theta)
            for d, theta in primitives.items()
        ]

    def kept_gate(self, kept: dict[str, tuple[np.ndarray, float]]) -> GatedPrimitives:
        """The primitives kept, {condition: (theta, check rate)}, one per condition that has
        one (in the conditions' order), gated by their postures: from a posture without its
        own, the nearest one's."""
        states = self.play.states
        return GatedPrimitives.of(
            [(st.posture, kept[c][0]) for c, st in states.items() if c in kept]
        )
