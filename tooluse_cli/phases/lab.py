"""The lab: bring the toy into the retrieval area with a sequence of at most `max_actions`
skills (paper Sections II-B, III-A, III-D).

A sequence ends early when the toy's centre is in the area. After P or R the arm returns to the
condition's posture and the toy stays; other skills start where the last ended. Each action is
chosen by a softmax over the afforded skills with preferences beta_aff * affordance + beta_q *
Q; a strategy plugin decides how Q is learned before the test (planning through the forward
models, trial and error in the simulator, or anything a plugin does)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tooluse_cli.bodies.modelgen import TOY_HEIGHT
from tooluse_cli.bodies.state import condition_state
from tooluse_cli.config import Config
from tooluse_cli.errors import UserError
from tooluse_cli.mind.library import SkillLibrary
from tooluse_cli.mind.qlearning import LinearQ
from tooluse_cli.mind.tasks import in_area
from tooluse_cli.perception.geometry import grid_cells_to_table
from tooluse_cli.phases.rollouts import name_code, run_dmp, skill_job


def area_cells(cfg: Config, shape: tuple[int, int], margin: float) -> np.ndarray:
    """The abstraction's cells (rows, cols) whose centre the eye's geometry puts in the
    retrieval area grown by `margin` (at half the toy's height): 1.0 there, else 0.0."""
    cells = grid_cells_to_table(cfg.camera, shape, TOY_HEIGHT / 2)
    return np.array([[in_area(cfg, xy, margin) for xy in row] for row in cells], float)


def toy_in_area(toy: np.ndarray, cells: np.ndarray) -> bool:
    """The goal test on a toy channel: at least half of the toy it shows (and some toy) lies on
    the area's `cells` (`area_cells`)."""
    total = float(toy.sum())
    return total >= 0.5 and float((toy * cells).sum()) >= 0.5 * total


@dataclass
class Step:
    afforded: list[str]
    probabilities: dict[str, float]
    chosen: str
    reward: float
    void: bool = False  # the physics diverged: the action did nothing (rollouts.run_dmp)

    def as_dict(self) -> dict:
        return {
            "afforded": self.afforded,
            "probabilities": self.probabilities,
            "chosen": self.chosen,
            "reward": self.reward,
            **({"void": True} if self.void else {}),
        }


class Lab:
    """What a strategy may use: the infant's skills, affordances and forward models, the
    action-selection rule, imagination, and real execution in the simulator."""

    def __init__(
        self,
        cfg: Config,
        library: SkillLibrary,
        skills: list[str],
        executor,
        rng: np.random.Generator,
        goal_test=None,
    ):
        # An infant restricted to some skills knows only what those skills taught it.
        if set(skills) != set(library.skills):
            library = library.restricted(skills)
        self.cfg, self.L, self.library, self.skills = cfg, cfg.lab, library, list(skills)
        self.ex, self.rng = executor, rng
        self.max_actions = self.L.max_actions
        self._goal_test = goal_test or self._toy_in_area
        self._area_cells = area_cells(
            cfg,
            np.shape(next(iter(library.condition_images.values())))[1:],
            cfg.lab.goal_area_margin,
        )

    # ---------------------------------------------------------------- knowledge --
    def affordances(self, image) -> dict[str, float]:
        x = np.asarray(image).ravel()
        return {a: float(self.library.skills[a].affordance.predict(x)[0]) for a in self.skills}

    def afforded(self, image) -> list[str]:
        """Afforded skills; when the image affords none, every skill is a candidate."""
        return self._candidates(self.affordances(image))

    def _candidates(self, aff: dict[str, float]) -> list[str]:
        chosen = [a for a, p in aff.items() if p > self.cfg.learning.affordance.threshold]
        return chosen or list(self.skills)

    def imagine(self, image, skill: str, rng: np.random.Generator | None = None) -> np.ndarray:
        """The image the skill's forward model expects after it: the blend of the outcomes it was
        trained on, kernel-weighted by how alike their starts are to `image`; with `rng`, one
        of those outcomes drawn by that weight (a sample model: an outcome that happened)."""
        fm, x = self.library.skills[skill].forward_model, np.asarray(image).ravel()
        out = fm.predict(x) if rng is None else fm.sample(x, rng)
        return out.reshape(np.shape(image))

    def imagined_goal(self, image) -> bool:
        """Does an (imagined) image match the goal: the toy in the retrieval area?"""
        return bool(self._goal_test(image))

    def _toy_in_area(self, image) -> bool:
        """The goal is the lab's, hardwired as in the paper: at least half of the toy the image
        shows lies, through the eye's known geometry, in the retrieval area. An imagined image
        is a forward model's blend of the outcomes it was trained on, a skill that retrieves in
        two runs of three a blend of the toy in the area and elsewhere: its centroid can fall
        outside the area although most of the toy is in it (docs/model.md, The lab)."""
        return toy_in_area(np.asarray(image)[0], self._area_cells)

    def new_q(self) -> LinearQ:
        dim = int(np.prod(np.shape(next(iter(self.library.condition_images.values())))))
        return LinearQ(self.skills, dim, self.L.alpha, self.L.gamma, self.L.q_bias)

    def policy(
        self, image, q: LinearQ | None, beta_q: float | None = None
    ) -> tuple[list[str], np.ndarray]:
        """The softmax over the afforded skills, preferences beta_affordance x affordance +
        beta_q (default `lab.beta_q`) x Q. -> (candidates, their probabilities)"""
        aff = self.affordances(image)
        cands = self._candidates(aff)
        qv = q.values(image) if q is not None else {}
        bq = self.L.beta_q if beta_q is None else beta_q
        prefs = np.array([self.L.beta_affordance * aff[a] + bq * qv.get(a, 0.0) for a in cands])
        p = np.exp(prefs - prefs.max())
        return cands, p / p.sum()

    def choose(
        self,
        image,
        q: LinearQ | None,
        beta_q: float | None = None,
        rng: np.random.Generator | None = None,
    ) -> tuple[str, list[str], dict[str, float]]:
        """A skill drawn by `policy` from `rng` (default: the lab's stream).
        -> (skill, candidates, their probabilities)"""
        cands, p = self.policy(image, q, beta_q)
        k = int((rng or self.rng).choice(len(cands), p=p))
        return cands[k], cands, {a: round(float(pk), 4) for a, pk in zip(cands, p)}

    # ----------------------------------------------------------------- acting --
    def execute(
        self,
        starts: list,
        skills: list[str],
        condition: str,
        rng: np.random.Generator | None = None,
        after: list[str | None] | None = None,
    ) -> list:
        """Run skills for real from their start states (one batch on the executor), each start
        left by the skill in `after` (None or absent: the condition itself; R after X runs its
        primitive after X), the motor noise drawn from `rng` (default: the lab's stream)."""
        home = condition_state(self.cfg, condition).posture
        jobs = [
            skill_job(
                a,
                self.library.skills[a].parameters,
                st,
                home,
                rng or self.rng,
                self.cfg.learning,
                noise=self.L.motor_noise,
                after=previous,
            )
            for st, a, previous in zip(starts, skills, after or [None] * len(starts))
        ]
        return self.ex.map(run_dmp, jobs)

    def retrieved(self, rollout) -> bool:
        return in_area(self.cfg, rollout.end.toy.xyz)

    def run_sequences(
        self,
        condition: str,
        q: LinearQ | None,
        n: int,
        learn: bool,
        rng: np.random.Generator | None = None,
    ) -> list[list[Step]]:
        """n real sequences from `condition`, `batch_sequences` side by side, their choices and
        motor noise drawn from `rng` (default: the lab's stream); with learn, Q is updated from
        each real transition (trial and error)."""
        start = condition_state(self.cfg, condition)
        image0 = self.library.condition_images[condition]
        traces: list[list[Step]] = []
        for first in range(0, n, self.L.batch_sequences):
            width = min(self.L.batch_sequences, n - first)
            states, images = [start] * width, [image0] * width
            steps: list[list[Step]] = [[] for _ in range(width)]
            active = list(range(width))
            for t in range(self.max_actions):
                picks = {i: self.choose(images[i], q, rng=rng) for i in active}
                rollouts = self.execute(
                    [states[i] for i in active],
                    [picks[i][0] for i in active],
                    condition,
                    rng,
                    [steps[i][-1].chosen if steps[i] else None for i in active],
                )
                for i, r in zip(list(active), rollouts):
                    skill, cands, probs = picks[i]
                    reward = 1.0 if self.retrieved(r) else 0.0
                    done = reward > 0 or t == self.max_actions - 1
                    if learn and q is not None:
                        q.update(
                            images[i],
                            skill,
                            reward,
                            r.image_after,
                            self.afforded(r.image_after),
                            done,
                        )
                    steps[i].append(Step(cands, probs, skill, reward, r.diverged))
                    states[i], images[i] = r.end, r.image_after
                    if reward > 0:
                        active.remove(i)
                if not active:
                    break
            traces += steps
        return traces


def setting_key(strategy: str, sequences: int, skills, condition: str) -> str:
    """One lab setting as text, "strategy|sequences|skills|condition" (skills sorted): what a
    lab stream is drawn from and a study's job is stored under (`parse_setting_key` reads it)."""
    return f"{strategy}|{sequences}|{','.join(sorted(skills))}|{condition}"


def parse_setting_key(key: str) -> tuple[str, int, tuple[str, ...], str]:
    strategy, sequences, skills, condition = key.split("|")
    return strategy, int(sequences), tuple(s for s in skills.split(",") if s), condition


def lab_rng(
    seed: int, strategy: str, sequences: int, skills, condition: str
) -> np.random.Generator:
    """The random stream a lab setting learns from (imagined or real learning sequences): the
    same infant, strategy, sequences, skills and condition always give the same result,
    whichever command or study asks for it."""
    return np.random.default_rng(
        [seed, name_code(setting_key(strategy, sequences, skills, condition)), 0x1AB5]
    )


def lab_test_rng(seed: int, skills, condition: str) -> np.random.Generator:
    """The random stream of a setting's test sequences (choices and motor noise): the same
    whatever the strategy and its number of learning sequences, so that two levels of planning,
    or planning and trial and error, are tested on the same draws and differ only by what they
    learned (common random numbers)."""
    return np.random.default_rng(
        [seed, name_code(setting_key("test", 0, skills, condition)), 0x7E57]
    )


def lab_condition(cfg, label: str) -> str:
    """The lab's `close` or `far` -> the condition it runs from (`lab_far_condition` for far)."""
    return "close" if label == "close" else cfg.lab_far_condition


def run_infant_lab(
    cfg, library, skills, strategy, condition: str, sequences: int, tests: int, executor
) -> dict:
    """One infant's lab in one setting: its Lab on the setting's own random stream, the
    strategy's learning, then the test sequences. Every command and the study call this, so
    the same setting gives the same numbers whichever asks."""
    lab = Lab(
        cfg,
        library,
        skills,
        executor,
        lab_rng(library.seed, strategy.name, sequences, skills, condition),
    )
    return run_condition(
        lab, strategy, condition, sequences, tests, lab_test_rng(library.seed, skills, condition)
    )


def summarise(traces: list[list[Step]]) -> dict:
    wins = [len(t) for t in traces if t and t[-1].reward > 0]
    return {
        "success": len(wins) / len(traces) if traces else 0.0,
        "mean_actions_to_success": float(np.mean(wins)) if wins else None,
    }


def run_condition(
    lab: Lab,
    strategy,
    condition: str,
    sequences: int,
    tests: int,
    rng: np.random.Generator | None = None,
) -> dict:
    """Let the strategy learn Q for `condition` with `sequences`, then run the test sequences
    on `rng` (default: what is left of the lab's stream)."""
    q = lab.new_q()
    try:
        strategy.learn(lab=lab, condition=condition, sequences=sequences, q=q)
    except UserError:
        raise
    except Exception as exc:
        from tooluse_cli.plugins import debug

        if debug():  # TOOLUSE_DEBUG=1: the strategy's own traceback, for whoever writes it
            raise
        raise UserError(
            f"lab strategy {strategy.name!r} failed: {type(exc).__name__}: {exc}"
        ) from None
    traces = lab.run_sequences(condition, q, tests, learn=False, rng=rng)
    return {**summarise(traces), "traces": [[s.as_dict() for s in t] for t in traces]}
