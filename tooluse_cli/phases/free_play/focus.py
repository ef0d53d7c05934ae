"""The event focus: what free play does when a detector signals a novel event. It learns the
event's skill from the actions that produced it (`focus`; with `learning.focus.gated`, one
primitive per initial posture, `focus_primitives`), checks its competence, keeps the most
competent, and inhibits the event once the skill produces it reliably or after
`learning.competence.refocus_limit` further focuses (docs/model.md, Free play)."""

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
    """The focuses of one infant's event skills. A detected event that is still novel makes the
    infant focus once it has occurred `learning.focus.starts` times (1: at its first occurrence):
    PI^BB learns its skill from the best of the actions that produced it, from every condition
    and most from the one where that action produced it. Then the event is inhibited, once the
    skill produces it reliably (competence: `learning.competence.threshold`, scored by
    `learning.competence.over`) or after `learning.competence.refocus_limit` further focuses:
    until then each new occurrence makes the infant focus again, from the better of its skill
    and the new action.

    What it keeps: `learned` {event: (theta, trial first seen, competence or None)},
    `producers` {event: [(trial, theta, condition)]}, `inhibited`, `focuses` (each focus's
    check rates by condition) and, for gated skills, `primitives` {event: {condition: (theta,
    its check rate)}}."""

    def __init__(self, play: Practice):
        self.play, self.L = play, play.L
        self.learned: dict[str, tuple[np.ndarray, int, float | None]] = {}
        self.producers: dict[str, list[tuple[int, np.ndarray, str]]] = {}
        self.inhibited: set[str] = set()
        self.focuses: dict[str, list[dict[str, float]]] = {}
        self.primitives: dict[str, dict[str, tuple[np.ndarray, float]]] = {}
        # With `learning.focus.per_posture`: each primitive's focuses so far, and the conditions
        # whose primitive is settled (competent, or out of refocuses) {event: {condition: n}}.
        self.tries: dict[str, dict[str, int]] = {}
        self.settled: dict[str, set[str]] = {}

    @property
    def per_posture(self) -> bool:
        return bool(self.L.focus.gated and self.L.focus.per_posture)

    def novel(self, name: str, c: str) -> bool:
        """Is event `name`, produced from condition `c`, novel (does it make the infant focus)?
        Per posture, until c's primitive is settled; else until the event is inhibited."""
        if self.per_posture:
            return c not in self.settled.get(name, set())
        return name not in self.inhibited

    def produced(self, name: str, trial: int, theta: np.ndarray, c: str) -> float | None:
        """A novel event `name` produced at `trial` by `theta` from `c`: focus on it if its time
        has come; -> the competence measured (None when no focus ran or none was measured)."""
        if name not in self.producers:
            self.play.progress(events.Focus(name, trial, self.play.trials))
        self.producers.setdefault(name, []).append((trial, theta, c))
        if self.per_posture:
            own = [t for t, _, where in self.producers[name] if where == c]
            return self.focus_posture(name, c) if len(own) >= self.L.focus.starts else None
        if name in self.learned:  # not yet competent: practise again, from the better of
            return self.focus(name, [(theta, c)])  # the kept skill and this action
        if len(self.producers[name]) == self.L.focus.starts:
            return self.first_focus(name)
        return None

    def learn_the_rest(self) -> None:
        """After exploration: learn the events seen fewer than `learning.focus.starts` times
        from what there is."""
        for name in self.producers:
            if self.per_posture:  # the postures never seen producing it: from what there is
                for c in self.play.states:
                    if c not in self.primitives.get(name, {}):
                        self.focus_posture(name, c)
            elif name not in self.learned:
                self.first_focus(name)

    def kept_rates(self, name: str) -> dict[str, float]:
        """The check rates of the skill kept: its first most competent focus."""
        return max(self.focuses[name], key=lambda rates: competence_score(self.L, rates))

    def first_focus(self, name: str) -> float | None:
        return self.focus(name, [(th, c) for _, th, c in self.producers[name]])

    def focus(self, name: str, actions: list[tuple[np.ndarray, str]]) -> float | None:
        """Learn `name`'s skill from the actions that produced its event, (theta, condition),
        and the skill kept so far (a refocus); -> its competence (None when not measured). The
        skill kept is the most competent of its focuses."""
        play = self.play
        attempt = len(self.focuses.setdefault(name, []))
        if self.L.focus.gated:
            return self.focus_primitives(name, actions, attempt)
        starts, seen_in = [th for th, _ in actions], [c for _, c in actions]
        if name in self.learned:  # the kept skill, from where its check went best
            rates = self.kept_rates(name)
            starts = [self.learned[name][0], *starts]
            seen_in = [max(rates, key=rates.get), *seen_in]
        theta = learn(
            play,
            play.tasks[name],
            starts,
            list(play.states),
            self.L.search.updates,
            seen_in,
            attempt,
            event=True,
        )
        if self.L.competence.refocus_limit == 0:  # nothing to decide: no runs spent on it
            self.learned[name] = (theta, self.producers[name][0][0], None)
            self.inhibited.add(name)
            return None
        rates = competence(play, play.tasks[name], theta, attempt)
        best = competence_score(self.L, rates)
        if not self.focuses[name] or best > competence_score(self.L, self.kept_rates(name)):
            self.learned[name] = (theta, self.producers[name][0][0], best)
        self.focuses[name].append(rates)
        if best >= self.L.competence.threshold or attempt >= self.L.competence.refocus_limit:
            self.inhibited.add(name)
        return best

    def focus_primitives(
        self, name: str, actions: list[tuple[np.ndarray, str]], attempt: int
    ) -> float | None:
        """A focus of a gated event skill: one primitive per condition, each searched on its
        own condition's runs with that condition's cost alone, the runs the ungated focus
        spends there (one a sample, and `learning.focus.repeats` more where an action produced
        the event). Primitive c starts from the better of the one kept for c (a refocus) and
        the actions that produced the event from c, or, where none did, every action. A
        refocus searches only the conditions whose primitive is not yet competent; each
        condition keeps its most competent primitive. Competence: as `focus`, on the rates of
        the primitives kept (the best far condition's, `learning.competence.over`)."""
        play, L = self.play, self.L
        task, kept = play.tasks[name], self.primitives.setdefault(name, {})
        todo = [c for c in play.states if c not in kept or kept[c][1] < L.competence.threshold]
        new = {}
        # Where the event has been produced: by an action from there, or by its kept primitive.
        seen = {c for *_, c in self.producers.get(name, [])} | {c for _, c in actions}
        seen |= {c for c, (_, rate) in kept.items() if rate > 0}
        # With demonstrations, the conditions that produced the event first: their primitives
        # show the others the way (`learning.search.discover_demo`).
        order = sorted(todo, key=lambda c: c not in seen) if L.search.discover_demo else todo
        for c in order:
            own = [th for th, where in actions if where == c]
            starts = ([kept[c][0]] if c in kept else []) + (own or [th for th, _ in actions])
            if c not in seen and L.search.discover_demo:
                starts = (
                    self.demonstrations(c, {**{d: th for d, (th, _) in kept.items()}, **new}, seen)
                    + starts
                )
            new[c] = self.search_primitive(task, c, starts, bool(own), attempt)
        gate = self.gate({**{c: th for c, (th, _) in kept.items()}, **new})
        if L.competence.refocus_limit == 0:  # nothing to decide: no runs spent on it
            self.learned[name] = (gate, self.producers[name][0][0], None)
            self.inhibited.add(name)
            return None
        rates = competence(play, task, gate, attempt, todo)
        for c, theta in new.items():
            if c not in kept or rates[c] > kept[c][1]:
                kept[c] = (theta, rates[c])
        now = {c: kept[c][1] for c in play.states}
        best = competence_score(L, now)
        self.learned[name] = (
            self.kept_gate(kept),
            self.producers[name][0][0],
            best,
        )
        self.focuses.setdefault(name, []).append(now)
        if best >= L.competence.threshold or attempt >= L.competence.refocus_limit:
            self.inhibited.add(name)
        return best

    def focus_posture(self, name: str, c: str) -> float | None:
        """A focus of one gated primitive (`learning.focus.per_posture`): the event produced
        from c, c's primitive is searched from the best of the one kept for c and the actions
        that produced the event from c (a discovery from that posture; with
        `learning.focus.foreign_starts`, and those from elsewhere; with
        `learning.search.discover_demo`, discovery first tries the primitives kept elsewhere
        that produce it, shown from c), on c's runs,
        and checked from c alone; it is settled once competent or out of refocuses, and the
        event inhibited once every posture's is. A posture the event was never produced from
        is learned once after exploration, from every action that produced it (`learn_the_rest`).
        -> the event skill's competence (`learning.competence.over`, over the primitives kept)."""
        play, L = self.play, self.L
        task, kept = play.tasks[name], self.primitives.setdefault(name, {})
        tries, settled = self.tries.setdefault(name, {}), self.settled.setdefault(name, set())
        attempt = tries.get(c, 0)
        producers = self.producers[name]
        own = [th for _, th, where in producers if where == c]
        others = [th for _, th, where in producers if where != c]
        # its own posture's actions (and, with `foreign_starts`, the others'), or the others'
        actions = own + others if own and L.focus.foreign_starts else own or others
        starts = ([kept[c][0]] if c in kept else []) + actions
        demos = []
        if L.search.discover_demo:  # discovery's first step: the working primitives, from c
            working = {d: th for d, (th, rate) in kept.items() if rate > 0 and d != c}
            demos = self.demonstrations(c, working, set(working))
        theta = self.search_primitive(task, c, starts, bool(own), attempt, demos)
        tries[c] = attempt + 1
        if L.competence.refocus_limit == 0:  # nothing to decide: no runs spent on it
            kept[c], best = (theta, np.nan), None
            settled.add(c)
        else:
            gate = self.kept_gate({**kept, c: (theta, 0.0)})
            rate = competence(play, task, gate, attempt, [c])[c]
            if c not in kept or rate > kept[c][1]:
                kept[c] = (theta, rate)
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
        """c's primitive searched on c's runs alone: the runs the ungated focus spends there,
        one a sample and `learning.focus.repeats` more where an action produced the event from
        c (`own`). -> its parameters."""
        runs = [c] * (1 + (self.L.focus.repeats if own else 0))
        return learn(
            self.play,
            task,
            starts,
            runs,
            self.L.search.updates,
            attempt=attempt,
            event=True,
            primitive=c,
            demos=demos,
        )

    def demonstrations(self, c: str, primitives: dict[str, np.ndarray], seen: set[str]) -> list:
        """The event's primitives of the conditions that produced it, each shown from c's
        posture in one movement (motor/blade.demonstration): starts for c's primitive."""
        states = self.play.states
        return [
            demonstration(dmp_of(self.play.cfg), states[c].posture, states[d].posture, theta)
            for d, theta in primitives.items()
            if d in seen and d != c
        ]

    def gate(self, thetas: dict[str, np.ndarray]) -> GatedPrimitives:
        """An event skill's primitives, one per condition that has one (in the conditions'
        order), gated by their postures: from a posture without its own, the nearest one's."""
        states = self.play.states
        return GatedPrimitives.of(
            [(st.posture, thetas[c]) for c, st in states.items() if c in thetas]
        )

    def kept_gate(self, kept: dict[str, tuple[np.ndarray, float]]) -> GatedPrimitives:
        """`gate` of the primitives kept, {condition: (theta, check rate)}."""
        return self.gate({c: th for c, (th, _) in kept.items()})
