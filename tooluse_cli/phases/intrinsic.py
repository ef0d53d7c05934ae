"""The intrinsic-motivation phase (free play): an infant explores with random DMPs, focuses on
novel events its detectors signal and learns their skills with PI^BB, learns R and P from
extrinsic rewards, then learns affordances and forward models from noisy executions.

Free play is separable by event class. Exploratory actions are independent of what was learned
(drawn in order from the infant's exploration stream, run in batches on the executor, so the
number of workers does not matter) and always use the whole budget; each skill is learned at
the detections of its own event (the first, and later ones while it is not yet produced
reliably) with its own random streams; R and P start from the best
random actions; every execution that trains affordances and forward models has its own noise
stream and records which skill (if any) led to its start. So an infant with fewer detectors has
exactly a subset of a fuller infant's skills and data (`SkillLibrary.restricted`), which is how
the study grows an infant under hypothesis 2 without relearning what it had."""

from __future__ import annotations

import time

import numpy as np

from tooluse_cli import events
from tooluse_cli.bodies.state import condition_state
from tooluse_cli.config import Config
from tooluse_cli.errors import ConfigError
from tooluse_cli.mind.kernel import KernelRegressor
from tooluse_cli.mind.library import Skill, SkillLibrary
from tooluse_cli.mind.tasks import EXTRINSIC, make_tasks
from tooluse_cli.motor import GatedPrimitives
from tooluse_cli.motor.subspace import shape_basis
from tooluse_cli.phases.rollouts import (
    name_code,
    param_sigma,
    repeated_jobs,
    run_dmp,
    skill_job,
    start_view,
    with_motor_noise,
)
from tooluse_cli.phases.skill_search import search_skill
from tooluse_cli.provenance import provenance

TIPS_PER_CONDITION = 25


class FreePlay:
    def __init__(
        self,
        cfg: Config,
        seed: int,
        detectors: dict,
        executor,
        progress: events.Progress | None = None,
    ):
        self.cfg, self.L, self.seed = cfg, cfg.learning, seed
        self.detectors = dict(sorted(detectors.items()))
        self.tasks = make_tasks(cfg, self.detectors)
        self.ex = executor
        self.progress = progress or events.ignore
        self.explore_rng = np.random.default_rng([seed, 0x1AB])
        self.states = {c: condition_state(cfg, c) for c in cfg.conditions}
        # Where skills may practise: the conditions, and R's hooked starts.
        self.practice_states = {
            **self.states,
            **{h: condition_state(cfg, h) for h in [*cfg.hooked_starts, *cfg.moved_starts]},
        }
        self.diverged = 0
        # Each search's learning curve, by skill: the share of its practice runs that
        # succeeded before the updates (`start_share`) and at each update, with the samples'
        # mean costs (what benchmarks/skill_probe.py plots).
        self.searches: dict[str, list[dict]] = {}
        # Where the trials go, by part of free play ("explore", "affordances", and for each
        # skill "<skill>/<part>": "search" (its starts and updates), "final" (the candidates'
        # repeats), "competence" (its checks)): what a budget cut is weighed against.
        self.spent: dict[str, int] = {}

    @property
    def trials(self) -> int:
        return sum(self.spent.values())

    # ---------------------------------------------------------------- helpers --
    def _stream(self, *key: int) -> np.random.Generator:
        """An independent random stream for one purpose of this infant."""
        return np.random.default_rng([self.seed, *key])

    def _map(self, jobs: list, part: str) -> list:
        """Run run_dmp jobs on the executor, counting the trials (by `part` of free play, and
        the void ones)."""
        self.spent[part] = self.spent.get(part, 0) + len(jobs)
        rollouts = self.ex.map(run_dmp, jobs)
        self.diverged += sum(r.diverged for r in rollouts)
        return rollouts

    def _run(self, thetas_and_states, part: str, return_arm=False) -> list:
        """Run (theta, start) pairs; with return_arm (P, R) the arm goes back to the start of
        the chain, which here is always a condition's posture."""
        return self._map(
            [(th, st, st.posture if return_arm else None) for th, st in thetas_and_states], part
        )

    def _random_action(self, rng: np.random.Generator | None = None) -> tuple[np.ndarray, str]:
        rng = rng or self.explore_rng
        names = list(self.states)
        c = names[rng.integers(len(names))]
        goal = self.states[c].posture + rng.normal(0.0, self.L.explore.goal_sigma, 7)
        w = rng.normal(0.0, self.L.explore.weight_sigma, 7 * self.L.dmp.n_basis)
        return np.r_[w, goal], c

    def _evaluate(
        self,
        task,
        thetas: np.ndarray,
        conditions: list[str],
        rng: np.random.Generator,
        part: str = "search",
        shares: list[float] | None = None,
        expand: bool = True,
    ) -> np.ndarray:
        """Mean cost of each theta over the conditions, a list that may name one several times
        (practised with motor noise, drawn from `rng`; with `learning.search.common_noise` every
        theta meets the same draw in each practice run). `shares`, if given, gets the share of
        the runs that succeeded (a learning curve's point). A single condition is run
        `learning.practice.single_condition_repeats` times, unless `expand` is false (an event
        primitive, whose focus spends the runs of one condition of the ungated focus)."""
        if len(conditions) == 1 and expand:
            conditions = conditions * self.L.practice.single_condition_repeats
        thetas = np.asarray(thetas, float)
        n, runs, dims = len(thetas), len(conditions), thetas.shape[1]
        if not self.L.practice.noise:
            noise = np.zeros((1, runs, dims))
        elif self._common_noise(task.name):
            noise = self.practice_noise(rng, (runs, dims))[None]
        else:
            noise = self.practice_noise(rng, (n * runs, dims)).reshape(n, runs, dims)
        noisy = thetas[:, None] + noise
        rs = self._run(
            [
                (noisy[i, j], self.practice_states[c])
                for i in range(n)
                for j, c in enumerate(conditions)
            ],
            f"{task.name}/{part}",
            return_arm=task.name in EXTRINSIC,
        )
        if shares is not None:
            shares.append(float(np.mean([bool(task.success(r)) for r in rs])))
        return np.array([task.cost(r) for r in rs]).reshape(n, runs).mean(1)

    def _common_noise(self, name: str) -> bool:
        """Do the samples of one of `name`'s updates meet the same motor-noise draws?"""
        own = self.L.extrinsic.common_noise if name in EXTRINSIC else None
        return self.L.search.common_noise if own is None else own

    def practice_noise(self, rng: np.random.Generator, shape: tuple[int, int]) -> np.ndarray:
        """Motor noise for `shape` = (practice runs, parameters): one draw per run."""
        return with_motor_noise(np.zeros(shape), rng, self.L)

    def optimiser(self):
        """The factory of the skill optimiser `learning.search.optimiser` names."""
        from tooluse_cli.plugins import pick, skill_optimisers

        return pick(skill_optimisers(self.cfg), self.L.search.optimiser, "skill optimiser")

    def learn(
        self,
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
        """Search `task`'s parameters from the best of `starts` (phases/skill_search.py), with
        the optimiser `learning.search.optimiser`. Each skill and attempt (a refocus is a new
        one) has its own streams, apart from other skills': the motor noise, the optimiser's and
        the draw of practice starts, so two optimisers meet the same noise.
        seen_in: the condition each start was run from when it produced the event; the updates
        then practise the chosen start's condition `learning.focus.repeats` more times a sample.
        draw: (pool, k): each update practises `conditions` and k of `pool`.
        event: an event skill's focus, searched in `learning.search.shape_directions`' subspace
        where set (R and P, with twenty updates, search every parameter).
        primitive: the condition of an event skill's gated primitive (`learning.focus.gated`):
        its streams are its own, and `conditions` are practised as given."""
        code, L = name_code(task.name), self.L
        key = (code, attempt) if primitive is None else (code, attempt, name_code(primitive))
        noise = self._stream(0x5C1, *key)
        factory = self.optimiser()
        sigma = param_sigma(L, L.search.weight_sigma, L.search.goal_sigma)
        k = samples or L.search.samples
        shares: list[float] = []

        def evaluate(thetas, conds, part):
            curve = shares if part == "search" else None
            return self._evaluate(task, thetas, conds, noise, part, curve, expand=primitive is None)

        directions = L.search.shape_directions if event else None
        theta, trace = search_skill(
            lambda x0, s: factory.create(x0, s, self._stream(0x5EA, *key), k, self.cfg),
            evaluate,
            starts,
            conditions,
            sigma=sigma,
            basis=shape_basis(L.dmp.n_basis, directions) if directions else None,
            updates=updates,
            candidates=L.final.candidates,
            repeats=L.final.repeats,
            focus=(seen_in, L.focus.repeats) if seen_in is not None else None,
            draw=(*draw, self._stream(0xD7A, *key)) if draw else None,
            patience=L.search.patience,
            on_update=lambda u: self.progress(
                events.SearchUpdate(task.name, u + 1, updates, self.trials)
            ),
        )
        self.searches.setdefault(task.name, []).append(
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

    def competence(
        self, task, theta, attempt: int, conditions: list[str] | None = None
    ) -> dict[str, float]:
        """How reliably a just-learned skill produces its event: its success rate from each
        condition over `learning.competence.runs` runs with motor noise (own streams per attempt).
        In `learning.competence.rounds` rounds, a condition stops once the threshold is settled for
        it (too many failures to reach it, or enough successes): the decision to inhibit is
        the full check's, a rate below the threshold is then measured on fewer runs."""
        hits = self.check_hits(task, theta, attempt, conditions)
        return {c: float(np.mean(h)) for c, h in hits.items()}

    def check_hits(
        self, task, theta, attempt: int, conditions: list[str] | None = None
    ) -> dict[str, list[bool]]:
        """The competence check's outcomes, run by run, per condition (see `competence`), of
        every condition or those named (a refocus of some of a skill's gated primitives)."""
        n, L = self.L.competence.runs, self.L
        key = (self.seed, 0xC0E, name_code(task.name), attempt)
        hits: dict[str, list[bool]] = {
            c: [] for c in (self.states if conditions is None else conditions)
        }
        rounds = L.competence.check_rounds
        for r in range(rounds):
            upto = n * (r + 1) // rounds
            which = {
                c: range(len(h), upto)
                for c, h in hits.items()
                if not check_settled(h, n, L.competence.threshold)
            }
            if not which:
                break
            rollouts = iter(
                self._map(
                    repeated_jobs(task.name, theta, self.states, n, key, L, which),
                    f"{task.name}/competence",
                )
            )
            for c, runs in which.items():
                hits[c] += [bool(task.success(next(rollouts))) for _ in runs]
        return hits

    def competence_score(self, rates: dict[str, float]) -> float:
        """One number for a skill's check rates (`learning.competence.over`): the best
        condition's, the best far condition's (the far postures afford every event skill,
        so it must work from them, not only from `close`), or the worst far condition's (a
        gated skill then refocuses until each far posture's primitive is competent)."""
        over = self.L.competence.over
        far = [v for c, v in rates.items() if over == "best" or c != "close"]
        return min(far) if over == "every_far" else max(far)

    # ------------------------------------------------------------------ phases --
    def explore(self) -> "Exploration":
        """Random actions for the whole budget, focusing on novel events (`Exploration`)."""
        return Exploration(self).run()

    def retrieve_conditions(self) -> list[str]:
        """The starts R practises from, one entry per run of each sample (one DMP for all)."""
        if not self.L.retrieve.from_hooked:
            return ["close"]
        return ["close"] * self.L.retrieve.close_weight + list(self.cfg.hooked_starts)

    def learn_retrieve(self, starts: list[np.ndarray]):
        """R's parameters: with `learning.retrieve.gated`, one DMP practised from `close`, one
        from the hooked starts (`learning.retrieve.hooked_per_update` of them each update) and,
        with `learning.retrieve.moved_per_update`, the moved starts (that many of them each
        update, by the primitive `moved_with` names), gated by the start (motor/gated.py; each
        on its own stream; a primitive of the moved starts' own, with `view_radius`, by where
        the eye sees the toy against the blade); else one DMP for `close` and the hooked
        starts."""
        task, L = self.tasks["R"], self.L
        if not (L.retrieve.gated and L.retrieve.from_hooked):
            return self.learn(
                task,
                starts,
                self.retrieve_conditions(),
                L.extrinsic.updates,
                samples=L.extrinsic.samples,
            )
        # Each primitive: (its fixed practice starts, the pool it draws k starts from each update).
        hooked, kh = list(self.cfg.hooked_starts), L.retrieve.hooked_per_update
        kinds = {
            "close": (["close"], [], 0),
            "hooked": (hooked, [], 0) if kh is None or kh >= len(hooked) else ([], hooked, kh),
        }
        moved, k = L.retrieve.moved_from or list(self.cfg.moved_starts), L.retrieve.moved_per_update
        where = L.retrieve.moved_with
        if k and where == "moved":  # its own primitive: all its starts an update, or k drawn
            kinds["moved"] = (moved, [], 0) if k >= len(moved) else ([], moved, k)
        elif k:
            fixed, pool, drawn = kinds[where]
            kinds[where] = (fixed, pool + moved, drawn + k)
        own = L.retrieve.moved_updates
        primitives = [
            self.learn(
                task,
                starts,
                fixed,
                own if kind == "moved" and own is not None else L.extrinsic.updates,
                attempt=i,
                samples=L.extrinsic.samples,
                draw=(pool, k) if pool else None,
            )
            for i, (kind, (fixed, pool, k)) in enumerate(kinds.items())
        ]
        # The moved primitive keyed by the eye's view of its starts (with `view_radius`).
        radius = L.retrieve.view_radius if "moved" in kinds else None
        seen = self.start_views(moved) if radius else {}
        return GatedPrimitives.of(
            [
                (self.practice_states[c].posture, theta, seen.get(c) if kind == "moved" else None)
                for theta, (kind, (fixed, pool, _)) in zip(primitives, kinds.items())
                for c in fixed + pool
            ],
            radius=radius or 0.0,
        )

    def start_views(self, names: list[str]) -> dict[str, np.ndarray]:
        """The eye's view of practice starts: where the toy lies against the tool tip there
        (phases/rollouts.eye_view; rendered in the workers, no trial run)."""
        views = self.ex.map(start_view, [self.practice_states[c] for c in names])
        missing = [c for c, v in zip(names, views) if v is None]
        if missing:
            raise ConfigError(
                f"config: the eye sees no toy or no tool tip at moved start {', '.join(missing)}: "
                "`learning.retrieve.view_radius` cannot key R's moved primitive there"
            )
        return dict(zip(names, views))

    def affordance_data(self, thetas: dict[str, np.ndarray]):
        """Noisy executions of every skill from every condition, and from the states the
        event skills lead to (two-step data: the lab chains skills).
        -> (data by skill: [(source skill or "", rollout)], successes by skill and condition,
        each condition's image)"""
        conds = list(self.states)
        first = [
            (name, c, k) for name in thetas for c in conds for k in range(self.L.affordance.repeats)
        ]
        rs = self._run_skills([(n, "", self.states[c], c, k) for n, c, k in first], thetas)
        data = {name: [] for name in thetas}
        successes = {name: {c: [] for c in conds} for name in thetas}
        images, second = {}, []
        for (name, c, k), r in zip(first, rs):
            data[name].append(("", r))
            successes[name][c].append(self.tasks[name].success(r))
            images.setdefault(c, r.image_before)
            if name not in EXTRINSIC and k == 0:
                second += [(n, name, r.end, c, 0) for n in thetas]
        self.progress(events.Affordances(self.trials))
        for (name, source, *_), r in zip(second, self._run_skills(second, thetas)):
            data[name].append((source, r))
        return data, successes, images

    def _run_skills(self, items, thetas) -> list:
        """Run (skill, source, start, condition, repeat) items, each with its own motor-noise
        stream; P and R return the arm to the condition's posture, as in the lab."""
        conds = list(self.states)
        jobs = []
        for name, source, start, c, k in items:
            rng = self._stream(0xAFF, name_code(name), name_code(source), conds.index(c), k)
            jobs.append(skill_job(name, thetas[name], start, self.states[c].posture, rng, self.L))
        return self._map(jobs, "affordances")

    def learn_extrinsic(self, explored: "Exploration", name: str):
        """R's or P's parameters, after exploration. R is rewarded with the toy at the tool
        tip: from `close` and from where other skills leave the tool (the hooked and moved
        starts: R retrieves what is at the tool, wherever it is); P, pulling the tool in, when
        the tool is away from the toy (the far conditions), as the paper's young infants do.
        Each starts from the most robust of the best random actions of exploration (not from
        event skills, so that R and P are the same whichever IM events an infant has)."""
        starts = [theta for *_, theta in explored.extrinsic_start[name]]
        if not starts:
            starts = [self._random_action(self._stream(0xE57, name_code(name)))[0]]
        self.progress(events.Focus(name, explored.explored, self.trials))
        if name == "R":
            return self.learn_retrieve(starts)
        far = [c for c in self.states if c != "close"]
        return self.learn(
            self.tasks[name],
            starts,
            far,
            self.L.extrinsic.updates,
            samples=self.L.extrinsic.samples,
        )

    def run(self) -> SkillLibrary:
        t0 = time.perf_counter()
        explored = self.explore()
        learned = explored.learned
        thetas = {n: th for n, (th, *_) in learned.items()}
        for name in EXTRINSIC[::-1]:  # R, then P
            thetas[name] = self.learn_extrinsic(explored, name)
        thetas = dict(sorted(thetas.items()))
        data, successes, images = self.affordance_data(thetas)
        skills = {}
        for name, theta in thetas.items():
            rs = [r for _, r in data[name]]
            found = learned.get(name)
            gate = theta if isinstance(theta, GatedPrimitives) else None
            skills[name] = Skill(
                name=name,
                theta=gate.thetas[0] if gate else theta,
                gate=gate,
                origin="extrinsic" if name in EXTRINSIC else "event",
                discovered_at_trial=found[1] if found else None,
                success={c: float(np.mean(v)) for c, v in successes[name].items()},
                afforded={},
                affordance=KernelRegressor.fit(
                    [r.image_before for r in rs],
                    [[self.tasks[name].success(r)] for r in rs],
                    self.L.affordance.kernel_bandwidth,
                ),
                forward_model=KernelRegressor.fit(
                    [r.image_before for r in rs],
                    [r.image_after for r in rs],
                    self.L.affordance.kernel_bandwidth,
                ),
                sources=[src for src, _ in data[name]],
                competence=found[2] if found else None,
            )
        samples = int(round(self.cfg.trial.duration / self.cfg.physics.record_period)) + 1
        shape = (0, samples, 3)  # a condition no exploratory action started from
        library = SkillLibrary(
            seed=self.seed,
            detectors=list(self.detectors),
            skills=skills,
            missing=sorted(set(self.detectors) - set(learned)),
            event_log=explored.log,
            trials=self.trials,
            wall_s=round(time.perf_counter() - t0, 2),
            condition_images=images,
            exploration_tips={
                c: np.array(v) if v else np.zeros(shape) for c, v in explored.tips.items()
            },
            provenance=provenance(self.cfg),
            affordance_threshold=self.L.affordance.threshold,
            diverged_trials=self.diverged,
            trials_by_part=dict(sorted(self.spent.items())),
        )
        library.update_afforded()
        return library


class Exploration:
    """Free play's exploration phase, stepped trial by trial: random actions for the whole
    budget. A detected event that is still novel makes the infant focus once it has occurred
    `learning.focus.starts` times (1: at its first occurrence): PI^BB learns its skill from the best
    of the actions that produced it, from every condition and most from the one where that action
    produced it. Then the event is inhibited, once the skill produces it reliably (competence:
    `learning.competence.threshold` from some condition) or after
    `learning.competence.refocus_limit` further focuses: until then each new occurrence makes the
    infant focus again, from the better of its skill and the new action. Events seen fewer than
    `learning.focus.starts` times are learned after exploration from what there is.

    What it leaves (after `run`): `learned` {event: (theta, trial first seen, competence or
    None)}, `log` (one entry per trial with events), `tips` {condition: tool-tip paths of the
    first exploratory actions}, `extrinsic_start` {R, P: [(cost, trial, theta)], best first}
    and `explored` (trials run)."""

    def __init__(self, play: FreePlay):
        self.play, self.L = play, play.L
        self.learned: dict[str, tuple[np.ndarray, int, float | None]] = {}
        self.producers: dict[
            str, list[tuple[int, np.ndarray, str]]
        ] = {}  # (trial, theta, condition)
        self.inhibited: set[str] = set()
        self.focuses: dict[str, list[dict[str, float]]] = {}  # each focus's competence by condition
        # Gated event skills (`learning.focus.gated`): the primitive kept for each condition,
        # with its check rate there.
        self.primitives: dict[str, dict[str, tuple[np.ndarray, float]]] = {}
        self.log: list[dict] = []
        self.tips: dict[str, list] = {c: [] for c in play.states}
        self.extrinsic_start: dict[str, list] = {"R": [], "P": []}
        self.explored = 0

    def run(self) -> "Exploration":
        play = self.play
        while self.explored < self.L.explore.trials:
            batch = [
                play._random_action()
                for _ in range(min(self.L.explore.batch, self.L.explore.trials - self.explored))
            ]
            rollouts = play._run([(th, play.states[c]) for th, c in batch], "explore")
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
        for name in self.producers:
            if name not in self.learned:
                self.first_focus(name)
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
            actions[trial] = play._random_action()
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
        for name in self.producers:
            if name not in self.learned:
                self.first_focus(name)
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
            "novel": [n for n in fired if n not in self.inhibited],
        }
        self.log.append(entry)
        for name in entry["novel"]:
            if name not in self.producers:
                self.play.progress(events.Focus(name, self.explored, self.play.trials))
            self.producers.setdefault(name, []).append((self.explored, theta, c))
            if name in self.learned:  # not yet competent: practise again, from the better of
                competence = self.focus(name, [(theta, c)])  # the kept skill and this action
            elif len(self.producers[name]) == self.L.focus.starts:
                competence = self.first_focus(name)
            else:
                continue
            if competence is not None:
                entry.setdefault("competence", {})[name] = competence

    def kept_rates(self, name: str) -> dict[str, float]:
        """The check rates of the skill kept: its first most competent focus."""
        return max(self.focuses[name], key=self.play.competence_score)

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
        theta = play.learn(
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
        rates = play.competence(play.tasks[name], theta, attempt)
        best = play.competence_score(rates)
        if not self.focuses[name] or best > play.competence_score(self.kept_rates(name)):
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
        for c in todo:
            own = [th for th, seen in actions if seen == c]
            starts = ([kept[c][0]] if c in kept else []) + (own or [th for th, _ in actions])
            runs = [c] * (1 + (L.focus.repeats if own else 0))
            new[c] = play.learn(
                task, starts, runs, L.search.updates, attempt=attempt, event=True, primitive=c
            )
        gate = self.gate({**{c: th for c, (th, _) in kept.items()}, **new})
        if L.competence.refocus_limit == 0:  # nothing to decide: no runs spent on it
            self.learned[name] = (gate, self.producers[name][0][0], None)
            self.inhibited.add(name)
            return None
        rates = play.competence(task, gate, attempt, todo)
        for c, theta in new.items():
            if c not in kept or rates[c] > kept[c][1]:
                kept[c] = (theta, rates[c])
        now = {c: kept[c][1] for c in play.states}
        best = play.competence_score(now)
        self.learned[name] = (
            self.gate({c: th for c, (th, _) in kept.items()}),
            self.producers[name][0][0],
            best,
        )
        self.focuses.setdefault(name, []).append(now)
        if best >= L.competence.threshold or attempt >= L.competence.refocus_limit:
            self.inhibited.add(name)
        return best

    def gate(self, thetas: dict[str, np.ndarray]) -> GatedPrimitives:
        """An event skill's primitives, one per condition, gated by the conditions' postures."""
        return GatedPrimitives.of([(st.posture, thetas[c]) for c, st in self.play.states.items()])


def check_settled(hits: list[bool], runs: int, threshold: float) -> bool:
    """Is a condition's outcome against the threshold settled after these of its `runs`
    check runs: too many failures to reach it, or enough successes?"""
    needed = int(np.ceil(threshold * runs - 1e-9))
    return len(hits) - sum(hits) > runs - needed or sum(hits) >= needed
