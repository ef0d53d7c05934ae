"""Hook specifications: the only place that defines what a `tooluse` plugin can provide.

Plugins implement hooks with the public marker `tooluse_cli.hookimpl`, are found through the
`tooluse` entry-point group, and are called with keyword arguments only. See docs/plugins.md.
"""

from __future__ import annotations

import pluggy

PROJECT = "tooluse"
hookspec = pluggy.HookspecMarker(PROJECT)
hookimpl = pluggy.HookimplMarker(PROJECT)


@hookspec
def tooluse_event_detectors(config):
    """Return the IM-event detectors this plugin contributes (a list).

    Each detector has a unique ``name`` (the skill its event drives, e.g. ``"N"``), a one-line
    ``description``, and ``detect(change) -> bool`` taking a
    `tooluse_cli.perception.change.ChangeObservation` (the toy masks of the change images
    before and after an action, their distance, the centroid shift and the residual). ``config``
    is the resolved `tooluse_cli.config.Config`. Optionally ``score(change) -> float`` (higher
    is better) shapes the cost PI^BB minimises while the skill is learned; without it the change
    distance is used. An infant detects the events of the detectors it is given; a detected,
    not yet learned event makes it focus and learn that skill.
    """


@hookspec
def tooluse_lab_strategies(config):
    """Return the lab strategies this plugin contributes (a list).

    A strategy has a unique ``name`` (what ``tooluse test-lab --strategy`` takes), a one-line
    ``description``, and ``learn(lab, condition, sequences, q)``, called before the test
    sequences of one condition: it may fill the Q-values ``q`` (a
    `tooluse_cli.mind.qlearning.LinearQ`; ``q.update(image, skill, reward, next_image,
    next_skills, done)``) using ``sequences`` learning sequences. ``lab`` is a
    `tooluse_cli.phases.lab.Lab`: ``lab.skills``, ``lab.max_actions``,
    ``lab.library.condition_images[condition]``, ``lab.afforded(image)``,
    ``lab.affordances(image)``, ``lab.choose(image, q)`` (the softmax rule), ``lab.imagine(image,
    skill)`` (forward model), ``lab.imagined_goal(image)``, and
    ``lab.run_sequences(condition, q, n, learn=True)`` (real sequences in the simulator). The
    test then selects actions by the softmax over afforded skills with affordance and Q
    preferences; a strategy that leaves ``q`` at zero chooses from affordances alone.
    """


@hookspec
def tooluse_hypotheses(config):
    """Return the hypotheses this plugin contributes (a list): how an infant's age shapes it.

    A hypothesis has a unique ``name`` (e.g. ``"h1"``), a one-line ``description``, and
    ``at_age(age, infant_seed, events) -> AgeSettings`` (`tooluse_cli.study.hypotheses`):
    which IM-event detectors the infant has at that age (its skill library then holds those
    skills plus R and P) and how many planning or learning sequences it gets in the lab.
    ``events`` lists the installed detector names in a fixed order. An infant must keep what
    it had as it grows: the detectors at an age include those of every younger age.
    """


@hookspec
def tooluse_skill_optimisers(config):
    """Return the skill optimisers this plugin contributes (a list).

    An optimiser factory has a unique ``name`` (what ``learning.search.optimiser`` takes), a
    one-line ``description``, and ``create(theta, sigma, rng, samples, config)`` returning an
    optimiser with ``ask() -> (samples, D)`` parameter vectors, ``tell(costs)`` their mean
    costs (lower is better), ``mean`` (its current estimate, D) and ``samples``. ``theta`` is
    the start (the exploratory action that produced the event, or the kept skill), ``sigma``
    per-parameter exploration noise (``learning.search``), ``rng`` a random stream of its own
    (the motor noise has another, so two optimisers meet the same noise). The first vector of
    every ask is to be its mean (the incumbent). Free play's loop
    (`tooluse_cli.phases.free_play.search`) runs up to ``learning.search.updates`` ask/tell
    rounds and checks what the optimiser answers (NaN or a wrong shape is one error line naming
    it and its plugin: `tooluse_cli.plugins.CheckedOptimiser`).
    """
