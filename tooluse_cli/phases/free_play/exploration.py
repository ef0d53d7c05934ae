"""Free play's exploration: random actions for the whole budget, stepped trial by trial, each
one's events handed to the event focus (the paper's Section II-B).

Exploratory actions are independent of what was learned: they are drawn in order from the
infant's exploration stream and run in batches on the executor, so the number of workers does
not matter, and a logged exploration can be replayed for one event class alone (`replay`)."""

from __future__ import annotations

import numpy as np

from tooluse_cli import events
from tooluse_cli.mind.tasks import EXTRINSIC
from tooluse_cli.phases.free_play.focus import EventFocus

TIPS_PER_CONDITION = 25


class Exploration(EventFocus):
    """The event focus driven by random actions (`run`), or by another infant's logged
    exploration (`replay`). Besides the focus's state (`EventFocus`) it leaves `log` (one entry
    per trial with events), `tips` {condition: tool-tip paths of the first exploratory
    actions}, `extrinsic_start` {R, P: [(cost, trial, theta)], best first} and `explored`
    (trials run)."""

    def __init__(self, play):
        super().__init__(play)
        self.rng = play.stream(0x1AB)  # the exploratory actions' stream
        self.log: list[dict] = []
        self.tips: dict[str, list] = {c: [] for c in play.states}
        self.extrinsic_start: dict[str, list] = {"R": [], "P": []}
        self.explored = 0

    def run(self) -> "Exploration":
        play = self.play
        while self.explored < self.L.explore.trials:
            batch = [
                play.random_action(self.rng)
                for _ in range(min(self.L.explore.batch, self.L.explore.trials - self.explored))
            ]
            rollouts = play.practise([(th, play.states[c]) for th, c in batch], "explore")
            for (theta, c), r in zip(batch, rollouts):
                self.explored += 1
                self.observe(theta, c, r)
                play.progress(
                    events.Explored(
                        self.explored,
                        self.L.explore.trials,
                        tuple(sorted(self.learned)),
                        play.trials,
                    )
                )
        self.learn_the_rest()
        return self

    def replay(self, event_log: list[dict]) -> "Exploration":
        """The focuses `run` would make, from another infant's logged exploration of the same
        seed and exploration settings instead of running it: the exploratory actions are drawn
        from the same stream (they do not depend on what was learned), the events this infant's
        detectors signalled are read from the log (detection does not depend on costs), and each
        focus, check and refocus runs as in `run`. So a change to a skill's cost or success is
        measured on that skill alone, for its focuses' trials only."""
        play, actions = self.play, {}
        for trial in range(1, self.L.explore.trials + 1):
            actions[trial] = play.random_action(self.rng)
        for entry in event_log:
            fired = [n for n in entry["events"] if n in play.detectors]
            if not fired:
                continue
            theta, c = actions[entry["trial"]]
            if c != entry["condition"]:
                raise ValueError(
                    f"the log's trial {entry['trial']} was run from {entry['condition']}, "
                    f"this infant's stream draws {c}: another seed or exploration config"
                )
            self.explored = entry["trial"]
            self.occurred(fired, theta, c)
        self.explored = self.L.explore.trials
        self.learn_the_rest()
        return self

    def observe(self, theta: np.ndarray, c: str, r) -> None:
        """One exploratory action's outcome: its tip path, the best starts of R (from close)
        and P, and the events it produced."""
        if len(self.tips[c]) < TIPS_PER_CONDITION:
            self.tips[c].append(r.tip_path)
        for name in EXTRINSIC:
            if name == "R" and c != "close":
                continue
            best = self.extrinsic_start[name]
            best.append((self.play.tasks[name].cost(r), self.explored, theta))
            best.sort(key=lambda item: item[:2])
            del best[self.L.extrinsic.starts :]
        fired = [n for n, det in self.play.detectors.items() if det.detect(r.change)]
        if fired:
            self.occurred(fired, theta, c)

    def occurred(self, fired: list[str], theta: np.ndarray, c: str) -> None:
        """Events seen at trial `explored`: log them, focus on the ones still novel."""
        entry = {
            "trial": self.explored,
            "condition": c,
            "events": fired,
            "novel": [n for n in fired if self.novel(n, c)],
        }
        self.log.append(entry)
        for name in entry["novel"]:
            competence = self.produced(name, self.explored, theta, c)
            if competence is not None:
                entry.setdefault("competence", {})[name] = competence
