"""Free play of one infant, from its first random action to its skill library: exploration
with the event focus, then R and P, then the affordance and forward-model data."""

from __future__ import annotations

import time

import numpy as np

from tooluse_cli.mind.kernel import KernelRegressor
from tooluse_cli.mind.library import Skill, SkillLibrary
from tooluse_cli.mind.tasks import EXTRINSIC
from tooluse_cli.motor import GatedPrimitives
from tooluse_cli.phases.free_play.affordances import affordance_data
from tooluse_cli.phases.free_play.exploration import Exploration
from tooluse_cli.phases.free_play.extrinsic import learn_extrinsic
from tooluse_cli.phases.free_play.practice import Practice
from tooluse_cli.provenance import provenance


class FreePlay(Practice):
    """One infant's free play (`run`), on its practice (`Practice`: streams, runs, trials)."""

    def explore(self) -> Exploration:
        """Random actions for the whole budget, focusing on novel events (`Exploration`)."""
        return Exploration(self).run()

    def run(self) -> SkillLibrary:
        t0 = time.perf_counter()
        explored = self.explore()
        learned = explored.learned
        thetas = {n: th for n, (th, *_) in learned.items()}
        for name in EXTRINSIC[::-1]:  # R, then P
            thetas[name] = learn_extrinsic(self, explored, name)
        thetas = dict(sorted(thetas.items()))
        data, successes, images = affordance_data(self, thetas)
        skills = {
            name: self.skill(name, theta, data[name], successes[name], learned.get(name))
            for name, theta in thetas.items()
        }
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

    def skill(self, name: str, theta, data: list, successes: dict, found) -> Skill:
        """A learned skill with its affordance and forward model fitted to its runs (`data`:
        [(source skill or "", rollout)]); `found`: the focus's (theta, trial, competence) of an
        event skill, None for R and P."""
        rs = [r for _, r in data]
        gate = theta if isinstance(theta, GatedPrimitives) else None
        bandwidth = self.L.affordance.kernel_bandwidth
        return Skill(
            name=name,
            theta=gate.thetas[0] if gate else theta,
            gate=gate,
            origin="extrinsic" if name in EXTRINSIC else "event",
            discovered_at_trial=found[1] if found else None,
            success={c: float(np.mean(v)) for c, v in successes.items()},
            afforded={},
            affordance=KernelRegressor.fit(
                [r.image_before for r in rs], [[self.tasks[name].success(r)] for r in rs], bandwidth
            ),
            forward_model=KernelRegressor.fit(
                [r.image_before for r in rs], [r.image_after for r in rs], bandwidth
            ),
            sources=[src for src, _ in data],
            competence=found[2] if found else None,
        )
