"""The study on real (tiny) infants: designs, the compare and longitudinal commands, resuming
after kill -9, Dask on a LocalCluster, and the claims' logic."""

import json
import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from tests.settings import TINY
from tests.test_cli import tooluse
from tooluse_cli.config import load_config
from tooluse_cli.plugins import hypotheses
from tooluse_cli.study import analysis, measures
from tooluse_cli.study.designs import Design, cells, cross_section_seeds

EVENTS = ["E", "N", "S", "T", "W"]
# Two ages, two infants (the same at both ages), short lab: every part of the study runs.
STUDY = [
    *TINY,
    "study.ages=[14, 24]",
    "study.h1_sequences=[0, 3]",
    "study.h2_skills=[3, 5]",
    "study.h2_sequences=3",
    "study.infants=2",
    "study.cross_section_seeds='shared'",
    "study.bootstrap=200",
    "lab.tests=2",
    "lab.max_actions=2",
]
SET = [a for item in STUDY for a in ("--set", item)]


def test_designs_share_identical_settings_and_seeds_follow_the_design():
    cfg = load_config()
    hyps = hypotheses(cfg)
    designs = [Design("h1", "planning"), Design("h2", "planning")]
    cs = cells(cfg, designs, hyps, EVENTS, {a: [7] for a in cfg.study.ages})
    assert len(cs) == 2 * 6 * 2
    keys = {(c.design, c.age, c.condition): c.job.key() for c in cs}
    # an H2 infant with all seven skills at 24 months is the H1 infant at 24 months: one job
    assert keys[("h1-planning", 24, "far")] == keys[("h2-planning", 24, "far")]
    assert keys[("h1-planning", 14, "far")] != keys[("h2-planning", 14, "far")]
    assert len({c.job.key() for c in cs}) < len(cs)
    shared = cross_section_seeds(cfg, 5)  # the default: the longitudinal ten at every age
    assert all(v == list(range(5, 15)) for v in shared.values())
    distinct = cross_section_seeds(
        load_config(overrides=["study.cross_section_seeds='distinct'"]), 100
    )
    assert sorted(s for v in distinct.values() for s in v) == list(range(100, 160))


def _cross(far_young, far_old, close=1.0, te=None):
    def design(f0, f1):
        return {
            14: {"close": {"mean": close}, "far": {"mean": f0}},
            24: {"close": {"mean": close}, "far": {"mean": f1}},
        }

    cross = {"h1-planning": design(far_young, far_old), "h2-planning": design(far_young, far_old)}
    if te is not None:
        cross["h2-trial-and-error"] = design(far_young - te, far_old - te)
    return cross


def test_claims_hold_and_fail_on_the_numbers():
    cfg = load_config(
        overrides=["study.ages=[14, 24]", "study.h1_sequences=[0, 50]", "study.h2_skills=[3, 7]"]
    )
    sudden = {
        "h1-planning": {
            "mean": 0.5,
            "ci_low": 0.4,
            "ci_high": 0.6,
            "infants_rising": 8,
            "infants": 10,
        },
        "h2-planning": {
            "mean": 0.9,
            "ci_low": 0.8,
            "ci_high": 1.0,
            "infants_rising": 6,
            "infants": 10,
        },
    }
    good = analysis.claims(cfg, _cross(0.1, 0.8, te=0.1), sudden)
    assert all(c["holds"] and c["verdict"] == "holds" for c in good.values()), good
    # Suddenness from too few rising curves, or trial and error against a flat planning curve,
    # cannot be judged: not "holds", and --check fails on it.
    few = {**sudden, "h2-planning": {**sudden["h2-planning"], "infants_rising": 4}}
    judged = analysis.claims(cfg, _cross(0.1, 0.8, te=0.1), few)["h2_more_sudden_than_h1"]
    assert (
        judged["verdict"] == "cannot judge"
        and not judged["holds"]
        and "4 of 10" in judged["because"]
    )
    flat = analysis.claims(cfg, _cross(0.1, 0.25, te=0.0), sudden)["trial_and_error_below_planning"]
    assert flat["verdict"] == "cannot judge" and not flat["holds"]
    assert (
        analysis.claims(cfg, _cross(0.3, 0.8), sudden)["far_rises_with_age"]["verdict"] == "fails"
    )
    assert not analysis.claims(cfg, _cross(0.3, 0.8), sudden)["far_rises_with_age"]["holds"]
    assert not analysis.claims(cfg, _cross(0.1, 0.8, close=0.85), sudden)[
        "close_high_at_every_age"
    ]["holds"]
    assert not analysis.claims(cfg, _cross(0.1, 0.8, te=-0.05), sudden)[
        "trial_and_error_below_planning"
    ]["holds"]
    overlap = {**sudden, "h2-planning": {"mean": 0.7, "ci_low": 0.55, "ci_high": 0.9}}
    assert not analysis.claims(cfg, _cross(0.1, 0.8), overlap)["h2_more_sudden_than_h1"]["holds"]
    undefined = {**sudden, "h2-planning": {"mean": None, "ci_low": None, "ci_high": None}}
    assert not analysis.claims(cfg, _cross(0.1, 0.8), undefined)["h2_more_sudden_than_h1"]["holds"]


def test_route_targets_count_the_infants_meeting_each_bound():
    """Ten infants, each meeting every route target but one: the counts, and the verdicts
    against the shares of `claims.route_*` (8 of 10 for hook then R, 7 for the rest but the
    singles and R from `close`, 9)."""
    cfg = load_config()
    good = {
        "best_single": 0.1,
        "best_hook": "S",
        "best_hook_then_R": 0.7,
        "close_R": 0.9,
        "close_afforded_then_R_min": 0.8,
        "far_affords_hook_not_R": True,
        "far_afforded": {c: ["P", "S", "T", "W"] for c in cfg.conditions if c != "close"},
    }
    misses = [
        ("best_single", 0.15),
        ("best_hook_then_R", 0.65),
        ("close_R", 0.85),
        ("close_afforded_then_R_min", 0.75),
        ("far_affords_hook_not_R", False),
        ("far_afforded", {c: ["S", "W", "P"] for c in good["far_afforded"]}),
    ]
    per_seed = {s: dict(good) for s in range(10)}
    for s, (key, value) in enumerate(misses):
        per_seed[s][key] = value
    t = measures.route_targets(cfg, per_seed)
    assert set(t["meeting"].values()) == {9}
    assert t["needed"] == {
        "single_from_far_le": 9,
        "hook_then_R_ge": 8,
        "R_from_close_ge": 9,
        "far_affords_hook_not_R": 7,
        "close_afforded_then_R_ge": 7,
        "far_side_affords_ge": 7,
    }
    assert all(t["claims"].values())
    for s in (6, 7):  # two more below the pair bound: 7 of 10, short of 8
        per_seed[s]["best_hook_then_R"] = 0.5
    t = measures.route_targets(cfg, per_seed)
    assert not t["claims"]["hook_then_R_ge"] and sum(t["claims"].values()) == 5
    assert sorted(t["hooks"]) == [str(s) for s in (0, 2, 3, 4, 5, 8, 9)]


def test_a_plugin_s_design_is_listed_beside_the_paper_s_and_judged_apart():
    """A third design (a plugin's h3) appears in the claims' lines beside h1 and h2, and the
    paper's claims are still judged on h1 and h2 (broken: h3's low `close` or flat far, or its
    suddenness, deciding a verdict)."""
    cfg = load_config(
        overrides=["study.ages=[14, 24]", "study.h1_sequences=[0, 50]", "study.h2_skills=[3, 7]"]
    )
    rising = {"mean": 0.5, "ci_low": 0.4, "ci_high": 0.6, "infants_rising": 8, "infants": 10}
    sudden = {
        "h1-planning": rising,
        "h2-planning": {**rising, "mean": 0.9, "ci_low": 0.8, "ci_high": 1.0},
        "h3-planning": {**rising, "mean": 0.3, "ci_low": 0.2, "ci_high": 0.4},
    }
    cross = _cross(0.1, 0.8, te=0.1)
    cross["h3-planning"] = _cross(0.5, 0.5, close=0.2)["h1-planning"]
    out = analysis.claims(cfg, cross, sudden)
    assert all(c["holds"] for c in out.values()), out
    assert "h3-planning lowest close 0.20" in out["close_high_at_every_age"]["because"]
    assert "h3-planning far 0.50" in out["far_rises_with_age"]["because"]
    assert "beside: h3-planning 0.30 [0.20, 0.40]" in out["h2_more_sudden_than_h1"]["because"]


def test_pearson_needs_infant_numbers():
    group = {a: {"far": {"mean": m}} for a, m in ((14, 0.0), (16, 0.2), (18, 0.5), (20, 0.9))}
    assert analysis.pearson_against(group, None) is None
    r = analysis.pearson_against(group, {14: 0.1, 16: 0.3, 18: 0.6, 20: 1.0, 22: 1.0})
    assert r == pytest.approx(np.corrcoef([0, 0.2, 0.5, 0.9], [0.1, 0.3, 0.6, 1.0])[0, 1], abs=1e-4)


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    """An uninterrupted compare on two workers."""
    root = tmp_path_factory.mktemp("study")
    out = tooluse(
        "compare",
        "--store",
        str(root / "store"),
        "--out",
        str(root / "out"),
        "--workers",
        "2",
        *SET,
    )
    assert out.returncode == 0, out.stderr
    (root / "stderr.txt").write_text(out.stderr)
    return root, json.loads((root / "out" / "summary.json").read_text())


@pytest.mark.sim
def test_without_a_terminal_the_study_prints_progress_lines(study):
    """Run from a script (stderr not a terminal), compare says what it does: the work to do,
    each infant learned, the lab jobs with the time left."""
    root, _ = study
    lines = (root / "stderr.txt").read_text().splitlines()
    assert any("to do:" in line and "expected trials" in line for line in lines), lines
    learned = [line for line in lines if " learned in " in line]
    assert len(learned) == 2 and all("libraries learned" in line for line in learned), lines
    assert any("lab jobs done" in line and "infants done 2/2" in line for line in lines), lines


@pytest.mark.sim
def test_compare_writes_the_summary_figures_and_report(study):
    root, s = study
    assert set(s["cross_section"]) == {"h1-planning", "h2-planning", "h2-trial-and-error"}
    for design in s["cross_section"].values():
        for age in ("14", "24"):
            for cond in ("close", "far"):
                cell = design[age][cond]
                assert 0.0 <= cell["mean"] <= 1.0 and cell["n"] == 2
    assert set(s["pearson_r"]) == set(s["cross_section"]) and s["pearson_r_note"]
    for d in s["suddenness"].values():
        assert {"mean", "ci_low", "ci_high"} <= set(d)
    assert set(s["claims"]) >= {
        "close_high_at_every_age",
        "far_rises_with_age",
        "h2_more_sudden_than_h1",
        "trial_and_error_below_planning",
    }
    assert all(isinstance(v, bool) for v in s["claims"].values())
    assert s["provenance"]["config"]["study"]["infants"] == 2
    for name in (
        "fig7_10_infant_data",
        "fig8a_h1_cross_section",
        "fig8b_h2_cross_section",
        "fig9_h2_planning_vs_te",
        "fig11a_h1_planning",
        "fig11b_h2_planning",
        "fig11c_h2_trial_and_error",
        "fig12_suddenness",
    ):
        for ext in (".png", ".svg"):
            assert (root / "out" / f"{name}{ext}").stat().st_size > 1000, name
    report = (root / "out" / "report.md").read_text()
    assert "## Claims" in report and "h2_more_sudden_than_h1" in report
    # every stored lab result keeps its worker time (the study benchmark's breakdown)
    with sqlite3.connect(root / "store" / "index.sqlite") as db:
        results = [json.loads(r) for (r,) in db.execute("SELECT result FROM lab_results")]
    assert results and all(r["wall_s"] > 0 for r in results)
    # the shared design: cross-section means are the longitudinal group's
    lon = s["longitudinal"]["h2-planning"]
    assert s["cross_section"]["h2-planning"]["24"]["far"]["mean"] == pytest.approx(
        np.mean([lon[k]["24"]["far"] for k in lon]), abs=1e-4
    )


@pytest.mark.sim
def test_longitudinal_reuses_the_store_and_agrees_with_compare(study):
    root, s = study
    before = {t: _rows(root / "store", t) for t in ("libraries", "lab_results")}
    out = tooluse(
        "longitudinal",
        "--hypothesis",
        "h2",
        "--strategy",
        "trial-and-error",
        "--store",
        str(root / "store"),
        "--out",
        str(root / "long"),
        "--json",
        *SET,
    )
    assert out.returncode == 0, out.stderr
    # nothing learned or tested again: the store is exactly as compare left it
    assert {t: _rows(root / "store", t) for t in before} == before
    long = json.loads(out.stdout)
    assert long["curves"] == s["longitudinal"]["h2-trial-and-error"]
    assert set(long["suddenness"]) == {"0", "1"}
    assert (root / "long" / "fig11_h2_trial_and_error.png").exists()


def _libraries_of(study_root: Path, dest: Path, forget: int = 0) -> Path:
    """A store holding the study's libraries and none of its lab results (so a test runs the
    lab jobs again, not the free play its point is not about), less `forget` of the libraries."""
    import shutil

    from tooluse_cli.store import RunStore

    shutil.copytree(study_root / "store", dest, ignore=shutil.ignore_patterns("locks"))
    with sqlite3.connect(dest / "index.sqlite") as db:
        db.execute("DELETE FROM lab_results")
    store = RunStore(dest)
    for key, _ in _rows(dest, "libraries")[:forget]:
        store.forget(key)
    return dest


def _rows(store, table):
    with sqlite3.connect(store / "index.sqlite") as db:
        return db.execute(f"SELECT key, created FROM {table}").fetchall()


def _children(pid: int) -> list[int]:
    out = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            out.append(int(stat.parent.name))
    return out


def _alive(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


@pytest.mark.sim
@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGINT])
def test_a_study_killed_or_interrupted_resumes_to_the_same_numbers(study, tmp_path, sig):
    """kill -9 of the parent alone, or Ctrl-C (SIGINT to the whole process group, as a terminal
    sends it), while the lab jobs run: no orphan workers, nothing finished lost, the rerun gives
    the same numbers. (The libraries come from the study's store: a library is stored whole or
    not at all, test_mind; here what is at stake is the lab results committed one by one.)"""
    root, s = study
    store, out = _libraries_of(root, tmp_path / "store"), tmp_path / "out"
    cmd = [
        sys.executable,
        "-m",
        "tooluse_cli",
        "compare",
        "--store",
        str(store),
        "--out",
        str(out),
        "--workers",
        "2",
        *SET,
    ]
    err_file = tmp_path / "stderr.txt"
    # A terminal's Ctrl-C reaches a process whose SIGINT is the default; a shell's background
    # job (`pytest ... &`) ignores it, and the child would inherit that: reset it.
    proc = subprocess.Popen(
        cmd,
        stdout=subprocess.DEVNULL,
        stderr=err_file.open("w"),
        start_new_session=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    deadline = time.time() + 240
    while time.time() < deadline and proc.poll() is None:  # kill once some lab results exist
        if (store / "index.sqlite").exists() and len(_rows(store, "lab_results")) >= 3:
            break
        time.sleep(0.5)
    assert proc.poll() is None, "the study finished before it could be killed"
    workers = _children(proc.pid)
    assert workers
    if sig == signal.SIGKILL:
        os.kill(proc.pid, signal.SIGKILL)  # the parent only: its workers must not live on
        proc.wait()
    else:
        os.killpg(proc.pid, signal.SIGINT)
        proc.wait(timeout=60)
        err = err_file.read_text()
        assert proc.returncode == 130, err
        assert err.strip().splitlines()[-1].startswith("error: interrupted"), err
    deadline = time.time() + 10
    while time.time() < deadline and any(_alive(w) for w in workers):
        time.sleep(0.2)
    orphans = [w for w in workers if _alive(w)]
    os.killpg(proc.pid, signal.SIGKILL) if orphans else None
    assert not orphans, "workers outlived the killed study"
    before = {t: dict(_rows(store, t)) for t in ("libraries", "lab_results")}
    assert len(before["libraries"]) == 2 and not (out / "summary.json").exists()
    lib_files = {
        k: (store / "libraries" / k / "library.json").stat().st_mtime_ns
        for k in before["libraries"]
    }
    res = tooluse("compare", "--store", str(store), "--out", str(out), "--workers", "2", *SET)
    assert res.returncode == 0, res.stderr
    after = {t: dict(_rows(store, t)) for t in ("libraries", "lab_results")}
    for table in before:  # nothing finished was computed again
        assert all(after[table][k] == v for k, v in before[table].items())
    assert all(
        (store / "libraries" / k / "library.json").stat().st_mtime_ns == m
        for k, m in lib_files.items()
    )
    resumed = json.loads((out / "summary.json").read_text())
    for key in ("cross_section", "longitudinal", "suddenness", "claims"):
        assert resumed[key] == s[key], key


@pytest.mark.sim
def test_a_bundle_of_lab_jobs_gives_each_job_what_it_gives_alone(study):
    """The lab jobs that share a test stream run in turn on one worker, the actions they have
    in common run once (runner.bundles, executors.Remembered): each job's result is the one it
    gives alone. Trial and error and planning with no learning sequences learn nothing, so
    their tests are the same actions: all of the second's are shared."""
    from tooluse_cli.executors import InWorker, Remembered, ensure_world
    from tooluse_cli.store import RunStore
    from tooluse_cli.study.designs import LabJob
    from tooluse_cli.study.runner import _run_job, bundle_trials, bundles

    root, _ = study
    cfg = load_config(overrides=STUDY)
    ensure_world(cfg.model_dump(mode="json"))
    key = _rows(root / "store", "libraries")[0][0]
    library = RunStore(root / "store").get_library(key)
    skills = tuple(sorted(library.skills))
    jobs = [
        LabJob(library.seed, skills, strategy, n, "close")
        for strategy, n in (("planning", 3), ("planning", 0), ("trial-and-error", 0))
    ]
    [bundle] = bundles(jobs, library)
    assert [(j.strategy, j.sequences) for j in bundle] == [
        ("trial-and-error", 0),
        ("planning", 3),
        ("planning", 0),
    ]
    first, *after = bundle_trials(cfg, bundle).values()  # later jobs' tests partly shared
    assert all(0 < w < first for w in after)
    shared = Remembered(InWorker())
    together = [_run_job(cfg, library.seed, library, j, shared) for j in bundle]
    alone = [_run_job(cfg, library.seed, library, j, InWorker()) for j in bundle]

    def without_wall(ran):
        return {k: v for k, v in ran.result.items() if k != "wall_s"}

    assert [without_wall(r) for r in together] == [without_wall(r) for r in alone]
    untaught = sum(len(t["skills"]) for t in together[0].result["tests"])
    assert shared.hits >= untaught >= cfg.lab.tests


@pytest.mark.sim
def test_dask_local_cluster_gives_the_same_numbers(study, tmp_path):
    """On Dask: one infant's free play (the other's library is stored) and every lab job."""
    distributed = pytest.importorskip("distributed")
    root, s = study
    store = _libraries_of(root, tmp_path / "store", forget=1)
    assert len(_rows(store, "libraries")) == 1
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
    ) as cluster:
        out = tooluse(
            "compare",
            "--executor",
            "dask",
            "--scheduler",
            cluster.scheduler_address,
            "--store",
            str(store),
            "--out",
            str(tmp_path / "out"),
            *SET,
        )
    assert len(_rows(store, "libraries")) == 2
    assert out.returncode == 0, out.stderr
    got = json.loads((tmp_path / "out" / "summary.json").read_text())
    for key in ("cross_section", "longitudinal", "suddenness", "claims"):
        assert got[key] == s[key], key


@pytest.mark.parametrize(
    "args, message",
    [
        (["longitudinal", "--hypothesis", "h9"], "unknown hypothesis 'h9' (installed: h1, h2"),
        (["longitudinal", "--strategy", "psychic"], "unknown lab strategy 'psychic'"),
        (["compare", "--executor", "dask"], "--executor dask needs --scheduler"),
        (["compare", "--executor", "slurm"], "unknown executor 'slurm'"),
        (["compare", "--set", "study.designs=['h1']"], "design 'h1' is not hypothesis:strategy"),
        (
            ["compare", "--set", "study.cross_section_seeds='some'"],
            "config: `study.cross_section_seeds`",
        ),
    ],
)
@pytest.mark.sim
def test_study_bad_input_is_one_line(args, message, tmp_path):
    out = tooluse(*args, "--store", str(tmp_path / "s"), "--out", str(tmp_path / "o"))
    assert out.returncode == 2
    assert message in out.stderr and len(out.stderr.strip().splitlines()) == 1, out.stderr


@pytest.mark.sim
def test_a_corrupt_store_is_an_error_not_a_recompute(tmp_path):
    store = tmp_path / "store"
    store.mkdir()
    (store / "index.sqlite").write_bytes(b"this is not a database" * 50)
    out = tooluse("compare", "--store", str(store), "--out", str(tmp_path / "o"), *SET)
    assert out.returncode == 2 and "unreadable" in out.stderr
    assert (store / "index.sqlite").read_bytes().startswith(b"this is not a database")


@pytest.mark.sim
def test_compare_with_digitised_infant_data_records_and_draws_it(study, tmp_path):
    root, s = study
    csv = tmp_path / "infants.csv"  # made-up test values, only to exercise the path
    csv.write_text(
        "design,age_months,condition,success,se,infant\n"
        "cross-section,14,far,0.0,0.0,\ncross-section,24,far,0.5,0.1,\n"
        "longitudinal,14,far,0.0,,A\nlongitudinal,24,far,1.0,,A\n"
    )
    out = tooluse(
        "compare",
        "--infant-data",
        str(csv),
        "--store",
        str(root / "store"),
        "--out",
        str(tmp_path / "out"),
        "--json",
        *SET,
    )
    assert out.returncode == 0, out.stderr
    got = json.loads(out.stdout)
    assert len(got["infant_data"]) == 4 and got["cross_section"] == s["cross_section"]
    assert got["pearson_r"] == {d: None for d in s["cross_section"]}  # two common ages < three
    assert (tmp_path / "out" / "fig7_10_infant_data.png").stat().st_size > 1000


@pytest.mark.sim
def test_compare_check_fails_when_a_claim_fails_and_verify_compares_runs(study, tmp_path):
    """The CI checks: `compare --check` exits 1 naming the claims that fail (the tiny study holds
    few); `verify` finds a rerun bit-identical (wall times aside) and a changed number not."""
    root, s = study
    failed = [k for k, v in s["claims"].items() if not v]
    assert failed, "the tiny study holds every claim: this test cannot see --check fail"
    out = tooluse(
        "compare", "--store", str(root / "store"), "--out", str(tmp_path / "again"), "--check", *SET
    )
    assert out.returncode == 1
    assert (
        out.stderr.strip().splitlines()[-1]
        == f"check: {len(failed)} of {len(s['claims'])} claims do not hold or cannot be judged: "
        f"{', '.join(failed)}"
    )
    assert "does not hold" in out.stdout  # the claims table is printed
    rerun = tmp_path / "again" / "summary.json"
    same = tooluse("verify", str(rerun), "--against", str(root / "out"))
    assert same.returncode == 0 and "agree within 0" in same.stdout, same.stdout
    changed = json.loads(rerun.read_text())
    changed["cross_section"]["h1-planning"]["24"]["far"]["mean"] += 0.01
    changed["provenance"]["config"]["lab"]["tests"] = 99
    changed["provenance"]["config_hash"] = "x"
    (tmp_path / "changed.json").write_text(json.dumps(changed))
    diff = tooluse("verify", str(tmp_path / "changed.json"), "--against", str(rerun))
    assert diff.returncode == 1
    assert (
        "cross_section.h1-planning.24.far.mean" in diff.stdout and "config.lab.tests" in diff.stdout
    )
    assert (
        tooluse(
            "verify", str(tmp_path / "changed.json"), "--against", str(rerun), "--tolerance", "0.02"
        ).returncode
        == 0
    )
    other = tooluse(
        "verify", str(tmp_path / "changed.json"), "--against", str(tmp_path / "nothing.json")
    )
    assert other.returncode == 2 and len(other.stderr.strip().splitlines()) == 1
    code = s["provenance"]["code"]
    assert (code["commit"] is None and code["dirty"] is None) or (
        len(code["commit"]) == 40 and isinstance(code["dirty"], bool)
    )
    assert len(s["provenance"]["config_hash"]) == 64
