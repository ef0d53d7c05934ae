"""Planning on a hand-made library (no simulation): Q-learning on imagined transitions through
the forward models, and the Q-learning step itself."""

import numpy as np
import pytest

from tooluse_cli.config import load_config
from tooluse_cli.mind.kernel import KernelRegressor
from tooluse_cli.mind.library import Skill, SkillLibrary
from tooluse_cli.mind.qlearning import LinearQ, features
from tooluse_cli.phases.lab import Lab
from tooluse_cli.plugins import lab_strategies


def image(toy, tool):
    """A (2, 1, 4) abstraction: the toy's and the tool's mass over four cells."""
    return np.array([[toy], [tool]], float)


FAR = image([1, 0, 0, 0], [0, 0, 0, 1])
HOOKED = image([1, 0, 0, 0], [0, 1, 0, 0])
RETRIEVED = image([0, 0, 0, 1], [0, 0, 1, 0])
# T from FAR moves part of the toy into the goal cell: once in eight runs far enough (share
# 0.9), else not (0.45). No outcome but the first is the goal, yet their blend is (share 0.52).
T_OUTCOMES = [image([0.1, 0, 0, 0.9], [0, 0, 0, 1])] + [image([0.55, 0, 0, 0.45], [0, 0, 0, 1])] * 7


def goal(img) -> bool:
    """The toy in the goal cell: at least half of its mass there."""
    toy = np.asarray(img)[0, 0]
    return toy.sum() >= 0.5 and toy[3] >= 0.5 * toy.sum()


def skill(name, rows) -> Skill:
    """A skill afforded everywhere whose forward model maps each row's start to its outcome."""
    x = [a for a, _ in rows]
    return Skill(
        name,
        np.zeros(3),
        "event",
        0,
        {},
        {},
        affordance=KernelRegressor.fit(x, [[1.0]] * len(x), 0.5),
        forward_model=KernelRegressor.fit(x, [b for _, b in rows], 0.5),
    )


def library() -> SkillLibrary:
    """Two chains from FAR: S (hooks, every time) then R (retrieves from the hook, every time),
    and T, which retrieves in one of its eight outcomes but in the blend of them always."""
    skills = {
        "S": skill("S", [(FAR, HOOKED)] * 3),
        "R": skill("R", [(HOOKED, RETRIEVED)] * 3 + [(FAR, FAR)] * 3),
        "T": skill("T", [(FAR, o) for o in T_OUTCOMES]),
    }
    return SkillLibrary(
        0, ["S", "T"], skills, [], [], 0, 0.0, {"close": HOOKED, "far_side": FAR}, {}
    )


def planned(overrides, sequences=50, seed=0):
    cfg = load_config(overrides=overrides)
    lab = Lab(cfg, library(), ["R", "S", "T"], None, np.random.default_rng(seed), goal_test=goal)
    q = lab.new_q()
    lab_strategies(cfg)["planning"].learn(lab=lab, condition="far_side", sequences=sequences, q=q)
    return lab, q


def first_choice(lab, q) -> str:
    cands, p = lab.policy(FAR, q)
    return cands[int(np.argmax(p))]


def test_the_hand_made_chains_are_what_they_say():
    lab, _ = planned([], sequences=0)
    rng = np.random.default_rng(1)
    assert lab.imagined_goal(lab.imagine(lab.imagine(FAR, "S"), "R"))
    assert lab.imagined_goal(lab.imagine(FAR, "T"))  # the blend passes ...
    sampled = [lab.imagined_goal(lab.imagine(FAR, "T", rng)) for _ in range(800)]
    assert 0.08 < np.mean(sampled) < 0.17  # ... one outcome in eight does


SEEDS = range(20)


def test_the_sample_model_imagines_only_outcomes_the_infant_saw():
    """lab.planning.model = sample (the default): an imagined outcome is one of the forward
    model's stored outcomes, drawn by kernel weight (here equal: T's eight outcomes from FAR),
    never their blend, which the blend model (no random stream) returns."""
    lab, _ = planned([], sequences=0)
    rng = np.random.default_rng(2)
    drawn = [lab.imagine(FAR, "T", rng) for _ in range(400)]
    which = [next(i for i, o in enumerate(T_OUTCOMES) if np.array_equal(d, o)) for d in drawn]
    assert 0.07 < np.mean(np.array(which) == 0) < 0.19  # the first outcome, one in eight
    assert not any(np.array_equal(lab.imagine(FAR, "T"), o) for o in T_OUTCOMES)


def test_planning_prefers_the_chain_that_works_in_what_the_infant_saw():
    """Planning through the product's defaults imagines outcomes that happened: T's one-step
    success is as rare as its outcomes, S then R is sure, so after 100 sequences the test policy
    starts with S, in every draw."""
    for seed in SEEDS:
        lab, q = planned([], 100, seed)
        assert first_choice(lab, q) == "S", seed
        assert q.value(FAR, "S") > q.value(FAR, "T"), seed


def test_no_planning_leaves_q_at_zero():
    _, q = planned([], sequences=0)
    assert all(np.all(w == 0) for w in q.w.values())


@pytest.mark.parametrize("bias", [False, True])
def test_linear_q_update_is_one_td_step_on_the_unit_features(bias):
    """One TD step on Q(x, A) alone, with and without the bias feature (the product's default,
    `lab.q_bias`, and LinearQ's own are without)."""
    assert LinearQ(["A"], 8, alpha=0.5, gamma=0.9).bias is False
    q = LinearQ(["A", "B"], 8, alpha=0.5, gamma=0.9, bias=bias)
    x, y = np.arange(8.0).reshape(2, 1, 4), np.ones((2, 1, 4))
    q.w["B"][:] = 1.0 / 3.0  # Q(y, B) = 1/3 |phi(y)|_1 ...
    qb, b_before = q.value(y, "B"), q.w["B"].copy()
    delta = q.update(x, "A", 0.0, y, ["B"], done=False)
    assert delta == pytest.approx(0.9 * qb)  # target gamma max Q(y, .), Q(x, A) was 0
    phi = features(x, bias)
    assert q.value(x, "A") == pytest.approx(0.5 * delta * float(phi @ phi))
    # done: the target is the reward alone; an explicit step size replaces alpha
    before = q.value(x, "A")
    delta = q.update(x, "A", 1.0, y, ["B"], done=True, alpha=0.1)
    assert delta == pytest.approx(1.0 - before)
    assert q.value(x, "A") == pytest.approx(before + 0.1 * delta * (1.0 + bias))  # |phi|^2
    assert np.array_equal(q.w["B"], b_before)  # the other skill's weights untouched
    # no next skills: nothing to bootstrap from
    assert q.update(y, "B", 0.0, x, [], done=False) == pytest.approx(-qb)
