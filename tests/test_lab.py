"""The lab protocol, the built-in strategies, the test-lab command and a third-party plugin."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from tests.settings import TINY
from tests.test_cli import tooluse
from tooluse_cli.bodies.state import condition_state
from tooluse_cli.errors import UserError
from tooluse_cli.executors import SerialExecutor
from tooluse_cli.phases.lab import Lab, run_condition
from tooluse_cli.plugins import lab_strategies

EXAMPLE = Path(__file__).parents[1] / "examples" / "tooluse-lookahead"


class Counting:
    """The real serial executor, counting the trials it runs."""

    def __init__(self, ex):
        self.ex, self.trials = ex, 0

    def map(self, fn, items):
        items = list(items)
        self.trials += len(items)
        return self.ex.map(fn, items)


@pytest.fixture(scope="module")
def ex(tiny_cfg):
    with SerialExecutor(tiny_cfg) as serial:
        yield Counting(serial)


def lab(cfg, library, ex, skills=None, seed=0):
    return Lab(cfg, library, skills or sorted(library.skills), ex, np.random.default_rng(seed))


@pytest.mark.sim
def test_only_afforded_skills_are_candidates_and_all_when_none_is(tiny_cfg, tiny_library, ex):
    """Mutation check: with `chosen or list(self.skills)` in Lab._candidates replaced by
    `list(self.skills)` (every skill a candidate) this test fails; it passes as written."""
    L = lab(tiny_cfg, tiny_library, ex)
    gated = 0
    for c, img in tiny_library.condition_images.items():
        aff = L.affordances(img)
        above = [a for a, p in aff.items() if p > tiny_cfg.learning.affordance.threshold]
        assert L.afforded(img) == (above or list(L.skills)), c
        gated += 0 < len(above) < len(L.skills)
    assert gated, "no condition affords some skills and not others: the gate is not exercised"


@pytest.mark.sim
def test_sequences_follow_the_protocol(tiny_cfg, tiny_library, ex):
    L = lab(tiny_cfg, tiny_library, ex)
    traces = L.run_sequences("far_side", L.new_q(), 3, learn=False)
    assert len(traces) == 3
    for t in traces:
        assert 1 <= len(t) <= tiny_cfg.lab.max_actions
        assert all(s.reward == 0 for s in t[:-1])  # a success ends the sequence
        for s in t:
            assert s.chosen in s.afforded and abs(sum(s.probabilities.values()) - 1) < 1e-3


@pytest.mark.sim
def test_after_p_or_r_the_arm_returns_and_the_toy_stays(tiny_cfg, tiny_library, ex):
    L = lab(tiny_cfg, tiny_library, ex)
    start = condition_state(tiny_cfg, "close")
    moved = L.execute([start], ["S"], "close")[0].end
    r = L.execute([moved], ["R"], "close")[0]
    np.testing.assert_array_equal(r.end.posture, start.posture)
    other = L.execute([moved], ["T"], "close")[0]
    assert not np.array_equal(other.end.posture, start.posture)


@pytest.mark.sim
def test_zero_sequences_choose_from_affordances_alone(tiny_cfg, tiny_library, ex):
    L = lab(tiny_cfg, tiny_library, ex)
    image = tiny_library.condition_images["far_side"]
    _, cands, probs = L.choose(image, L.new_q())
    aff = L.affordances(image)
    pref = np.array([tiny_cfg.lab.beta_affordance * aff[a] for a in cands])
    expect = np.exp(pref - pref.max()) / np.exp(pref - pref.max()).sum()
    np.testing.assert_allclose([probs[a] for a in cands], expect, atol=1e-4)


@pytest.mark.sim
def test_planning_costs_no_simulation_trial_and_error_does(tiny_cfg, tiny_library, ex):
    strategies = lab_strategies(tiny_cfg)
    L = lab(tiny_cfg, tiny_library, ex)
    q = L.new_q()
    before = ex.trials
    strategies["planning"].learn(lab=L, condition="far_side", sequences=20, q=q)
    assert ex.trials == before
    q2 = L.new_q()
    strategies["trial-and-error"].learn(lab=L, condition="far_side", sequences=2, q=q2)
    assert ex.trials > before


def _toy_at(cell):
    img = np.zeros((2, 4, 4))
    img[0][cell] = 1.0
    return img


def synthetic_library():
    """A known lab problem: from `far` only H (hook) leads on, then R retrieves; P does nothing."""
    from tooluse_cli.mind.kernel import KernelRegressor
    from tooluse_cli.mind.library import Skill, SkillLibrary

    far, hooked, area = _toy_at((0, 0)), _toy_at((1, 1)), _toy_at((3, 3))
    outcome = {"H": [hooked, hooked], "R": [far, area], "P": [far, hooked]}
    skills = {}
    for name, nxt in outcome.items():
        fm = KernelRegressor.fit([far, hooked], nxt, 0.1)
        aff = KernelRegressor.fit([far, hooked], [[1.0], [1.0]], 0.1)
        skills[name] = Skill(name, np.zeros(77), "event", 1, {}, {}, aff, fm)
    return SkillLibrary(0, ["H"], skills, [], [], 0, 0.0, {"far_side": far, "close": hooked}, {})


def test_planning_finds_the_two_step_sequence_in_imagination(tiny_cfg):
    lib = synthetic_library()
    L = Lab(
        tiny_cfg,
        lib,
        ["H", "P", "R"],
        None,
        np.random.default_rng(0),
        goal_test=lambda image: image[0][3, 3] > 0.5,
    )
    far, hooked = lib.condition_images["far_side"], lib.condition_images["close"]
    assert L.imagined_goal(L.imagine(hooked, "R")) and not L.imagined_goal(L.imagine(far, "R"))
    q = L.new_q()
    lab_strategies(tiny_cfg)["planning"].learn(lab=L, condition="far_side", sequences=50, q=q)
    at_far, at_hooked = q.values(far), q.values(hooked)
    assert at_hooked["R"] > 0.5 and at_hooked["R"] > max(at_hooked["H"], at_hooked["P"])
    assert at_far["H"] > at_far["R"] and at_far["H"] > at_far["P"]
    probs = L.choose(far, q)[2]
    assert probs["H"] > 0.8
    untrained = L.new_q()
    lab_strategies(tiny_cfg)["planning"].learn(
        lab=L, condition="far_side", sequences=0, q=untrained
    )
    assert all(np.all(w == 0) for w in untrained.w.values())


@pytest.mark.sim
def test_goal_test_sees_the_toy_in_the_area_and_only_there(tiny_cfg, tiny_library, ex):
    from tooluse_cli.bodies.state import WorldState, toy_rest_pose
    from tooluse_cli.executors import worker_world
    from tooluse_cli.perception.filters import abstraction

    L = lab(tiny_cfg, tiny_library, ex)
    world = worker_world()
    cx, cy = tiny_cfg.scene.area_centre
    posture = condition_state(tiny_cfg, "close").posture

    def seen(x, y):
        state = WorldState(posture, toy_rest_pose((x, y)))
        return abstraction(
            world.cameras.eye(state), world.cameras.change(state), tiny_cfg.perception
        )

    for dx, dy in ((0.0, 0.0), (0.03, -0.03), (-0.03, 0.02)):
        assert L.imagined_goal(seen(cx + dx, cy + dy))
    assert not L.imagined_goal(tiny_library.condition_images["close"])
    assert not L.imagined_goal(seen(cx + 0.08, cy))  # just north of the area
    assert not L.imagined_goal(seen(cx, cy + 0.09))  # just west of it
    # At the middle of each edge: a toy whose centre is 5 mm inside is in the area, as the real
    # reward has it (with the cells of the bare square, 0.44 of the toy north of the edge was
    # seen in it); 15 mm outside it is not (goal_area_margin, benchmarks/goal_test.py).
    half = tiny_cfg.scene.area_size / 2
    for axis in (0, 1):
        for side in (1, -1):
            for depth, expected in ((0.005, True), (-0.015, False)):
                xy = [cx, cy]
                xy[axis] += side * (half - depth)
                assert L.imagined_goal(seen(*xy)) is expected, (axis, side, depth)


@pytest.mark.sim
def test_skills_restrict_the_infant(tiny_cfg, tiny_library, ex):
    res = run_condition(
        lab(tiny_cfg, tiny_library, ex, ["P", "R"]),
        lab_strategies(tiny_cfg)["planning"],
        "close",
        5,
        2,
    )
    for t in res["traces"]:
        for s in t:
            assert set(s["afforded"]) <= {"P", "R"}
    with pytest.raises(UserError, match="lacks skill 'N'"):
        lab(tiny_cfg, tiny_library, ex, ["P", "R", "N"])


@pytest.mark.sim
def test_a_failing_strategy_is_named(tiny_cfg, tiny_library, ex):
    class Broken:
        name = "broken"

        def learn(self, lab, condition, sequences, q):
            raise ZeroDivisionError("oops")

    with pytest.raises(UserError, match="lab strategy 'broken' failed: ZeroDivisionError: oops"):
        run_condition(lab(tiny_cfg, tiny_library, ex), Broken(), "close", 1, 1)


@pytest.mark.sim
def test_a_failing_strategy_keeps_its_traceback_under_debug(
    tiny_cfg, tiny_library, ex, monkeypatch
):
    class Broken:
        name = "broken"

        def learn(self, lab, condition, sequences, q):
            raise ZeroDivisionError("oops")

    monkeypatch.setenv("TOOLUSE_DEBUG", "1")
    with pytest.raises(ZeroDivisionError, match="oops"):
        run_condition(lab(tiny_cfg, tiny_library, ex), Broken(), "close", 1, 1)


@pytest.fixture(scope="module")
def stored_library(tiny_library, tmp_path_factory):
    path = tmp_path_factory.mktemp("lib") / "infant0"
    tiny_library.save(path)
    return path


def _set(args):
    for item in TINY:
        args += ["--set", item]
    return args


@pytest.mark.sim
def test_test_lab_command(stored_library, tmp_path):
    out = tooluse(
        *_set(
            [
                "test-lab",
                "--library",
                str(stored_library),
                "--strategy",
                "planning",
                "--sequences",
                "10",
                "--tests",
                "2",
                "--out",
                str(tmp_path),
                "--json",
                "--workers",
                "1",
            ]
        )
    )
    assert out.returncode == 0, out.stderr
    s = json.loads(out.stdout)
    assert s["strategy"] == "planning" and s["sequences"] == 10
    assert set(s["success"]) == {"close", "far"} and all(0 <= v <= 1 for v in s["success"].values())
    assert len(s["traces"]["far"]) == 2
    step = s["traces"]["close"][0][0]
    assert {"afforded", "probabilities", "chosen", "reward"} <= set(step)
    assert json.loads((tmp_path / "summary.json").read_text()) == s


@pytest.mark.parametrize(
    "extra, message",
    [
        (
            ["--strategy", "magic"],
            "unknown lab strategy 'magic' (installed: planning, trial-and-error",
        ),
        (["--skills", "P,R,N"], "--skills 'P,R,N': unknown skill 'N' (this infant has P, R"),
        (["--condition", "middle"], "unknown condition 'middle'"),
    ],
)
@pytest.mark.sim
def test_test_lab_bad_input(stored_library, extra, message):
    out = tooluse(*_set(["test-lab", "--library", str(stored_library), "--tests", "1", *extra]))
    assert out.returncode == 2 and message in out.stderr, out.stderr
    assert len(out.stderr.strip().splitlines()) == 1


@pytest.mark.sim
def test_missing_library_is_a_clear_error(tmp_path):
    out = tooluse(
        "test-lab", "--library", str(tmp_path / "nothing"), "--store", str(tmp_path / "s")
    )
    assert out.returncode == 2 and "no skill library" in out.stderr


@pytest.fixture
def lookahead_installed(tmp_path):
    """The example package installed as a user installs it (pip builds and installs it), into
    a folder of its own that the commands see on PYTHONPATH: the test environment is left as
    it was, whatever happens to the test."""
    import os
    import shutil

    src, site = tmp_path / "src", tmp_path / "site"
    shutil.copytree(EXAMPLE, src, ignore=shutil.ignore_patterns("build", "*.egg-info"))
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "--disable-pip-version-check",
            "-q",
            "install",
            "--no-deps",
            "--target",
            str(site),
            str(src),
        ],
        check=True,
        capture_output=True,
        timeout=300,
    )
    return {"PYTHONPATH": os.pathsep.join([str(site), os.environ.get("PYTHONPATH", "")])}


@pytest.mark.sim
def test_third_party_strategy_installs_lists_and_runs(lookahead_installed, stored_library):
    listed = tooluse("plugins", env=lookahead_installed)
    assert "lookahead" in listed.stdout and "tooluse-lookahead" in listed.stdout
    assert "lookahead" not in tooluse("plugins").stdout  # nothing left in the environment
    out = tooluse(
        *_set(
            [
                "test-lab",
                "--library",
                str(stored_library),
                "--strategy",
                "lookahead",
                "--sequences",
                "0",
                "--tests",
                "2",
                "--json",
                "--workers",
                "1",
            ]
        ),
        env=lookahead_installed,
    )
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout)["strategy"] == "lookahead"


@pytest.mark.sim
def test_lab_results_do_not_depend_on_the_number_of_workers(tiny_cfg, tiny_library, ex):
    from tooluse_cli.executors import LocalExecutor

    strategy = lab_strategies(tiny_cfg)["trial-and-error"]
    serial = run_condition(lab(tiny_cfg, tiny_library, ex, seed=7), strategy, "far_side", 2, 2)
    with LocalExecutor(tiny_cfg, workers=2) as pool:
        parallel = run_condition(
            lab(tiny_cfg, tiny_library, pool, seed=7), strategy, "far_side", 2, 2
        )
    assert parallel == serial
