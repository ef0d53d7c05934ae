"""Running a study: every infant's free play and lab jobs, resumable, on any executor.

The units of work are an infant's skill library (free play with all detectors; a younger H2
infant is that library restricted, never relearned) and the lab jobs the designs need from it,
in bundles of those that share a test stream (`bundles`: what they do alike is done once).
Workers return plain results; only this process writes the store, one transaction per unit,
so a study killed at any moment keeps everything finished and, started again, computes only
the rest. Every job is
seeded by its own setting, so the numbers do not depend on order, executor or interruptions."""

from __future__ import annotations

import os
import shutil
import threading
import time
from dataclasses import dataclass
from pathlib import Path

from tooluse_cli import events
from tooluse_cli.config import Config
from tooluse_cli.mind.library import SkillLibrary
from tooluse_cli.store import RunStore, lab_result_key, library_key
from tooluse_cli.study import shipped as ship
from tooluse_cli.study.designs import Cell, LabJob


@dataclass(frozen=True)
class Task:
    """Learn an infant's library (no jobs), or run lab jobs on it, in turn (`bundles`)."""

    cfg_data: dict
    seed: int
    detectors: tuple[str, ...]
    library: SkillLibrary | None = None
    jobs: tuple[LabJob, ...] = ()
    note: str | None = None  # where free play notes its trials so far (TrialNotes)


NOTE_EVERY_S = 5.0  # a worker notes its infant's trials at most this often
WATCH_EVERY_S = 10.0  # the command reads the notes this often


class _NoteTrials:
    """In a worker: free play's progress events -> its trials so far, written to one small file
    at most every NOTE_EVERY_S (replaced whole, so a reader never sees half of it). Best
    effort: a note that cannot be written (a remote Dask worker's disk) is skipped."""

    def __init__(self, path: str):
        self.path, self.last = Path(path), 0.0

    def __call__(self, event) -> None:
        trials, now = getattr(event, "trials", None), time.monotonic()
        if trials is None or now - self.last < NOTE_EVERY_S:
            return
        self.last = now
        try:
            tmp = self.path.with_suffix(".tmp")
            tmp.write_text(str(int(trials)))
            tmp.replace(self.path)
        except OSError:
            pass


class TrialNotes:
    """The trials of the infants still learning, for a study's progress between finished units:
    each infant's worker notes its count in a file under the run store's `progress/`, in a
    directory of this command's own (two commands on one store do not mix), which a thread
    here reads every WATCH_EVERY_S and reports (events.TrialsRunning). Removed when done."""

    def __init__(self, root: Path, progress: events.Progress):
        self.dir = Path(root) / "progress" / f"{os.getpid()}-{time.time_ns()}"
        self.dir.mkdir(parents=True, exist_ok=True)
        self.progress, self._stop = progress, threading.Event()
        self._watch = threading.Thread(target=self._run, daemon=True)
        self._watch.start()

    def path(self, seed: int) -> str:
        return str(self.dir / f"{seed}.trials")

    def finished(self, seed: int) -> None:
        Path(self.path(seed)).unlink(missing_ok=True)

    def running(self) -> tuple[int, int]:
        """(trials noted, infants noting)."""
        counts = []
        for note in self.dir.glob("*.trials"):
            try:
                counts.append(int(note.read_text()))
            except (OSError, ValueError):
                continue
        return sum(counts), len(counts)

    def _run(self) -> None:
        while not self._stop.wait(WATCH_EVERY_S):
            trials, infants = self.running()
            if infants:
                self.progress(events.TrialsRunning(trials, infants))

    def close(self) -> None:
        self._stop.set()
        self._watch.join()
        shutil.rmtree(self.dir, ignore_errors=True)


@dataclass(frozen=True)
class Learned:
    """A task's outcome: an infant's free play."""

    seed: int
    library: SkillLibrary
    wall_s: float


@dataclass(frozen=True)
class Ran:
    """A task's outcome: one lab job, `result` as the store keeps it (the fields
    `store.check_lab_result` checks, an example trace and the job's wall time)."""

    seed: int
    job: str
    result: dict
    wall_s: float


def run_task(task: Task) -> Learned | list[Ran]:
    """In a worker: free play with all detectors, or lab jobs on the given library, in turn,
    each action they share run once (`bundles`)."""
    from tooluse_cli.executors import InWorker, Remembered, ensure_world
    from tooluse_cli.phases.free_play import FreePlay
    from tooluse_cli.plugins import resolve_detectors

    t0 = time.perf_counter()
    cfg = ensure_world(task.cfg_data).cfg
    if not task.jobs:
        noted = _NoteTrials(task.note) if task.note else None
        detectors = resolve_detectors(cfg, list(task.detectors))
        library = FreePlay(cfg, task.seed, detectors, InWorker(), noted).run()
        return Learned(task.seed, library, round(time.perf_counter() - t0, 2))
    ex = Remembered(InWorker())
    return [_run_job(cfg, task.seed, task.library, job, ex) for job in task.jobs]


def _available(job: LabJob, library: SkillLibrary | None) -> list[str]:
    """The job's skills the library has (events it never found are absent; all of them for an
    infant still to learn)."""
    return [s for s in job.skills if library is None or s in library.skills]


def bundles(jobs: list[LabJob], library: SkillLibrary | None) -> list[tuple[LabJob, ...]]:
    """One infant's lab jobs in bundles of those that share a test stream (the same skills and
    condition: phases/lab.lab_test_rng), run in turn on one worker so that the test actions
    they have in common run once (executors.Remembered); every job's result is the same as
    alone. In a bundle trial and error first, then planning by sequences, most first."""
    groups: dict[tuple, list[LabJob]] = {}
    for job in jobs:
        groups.setdefault((tuple(_available(job, library)), job.condition), []).append(job)
    return [
        tuple(sorted(g, key=lambda j: (j.strategy == "planning", -j.sequences, j.key())))
        for g in groups.values()
    ]


def _run_job(cfg: Config, seed: int, library: SkillLibrary, job: LabJob, ex) -> Ran:
    """One lab job on `library` with executor `ex`."""
    from tooluse_cli.phases.lab import lab_condition, run_infant_lab
    from tooluse_cli.plugins import lab_strategies

    t0 = time.perf_counter()
    skills = _available(job, library)
    res = run_infant_lab(
        cfg,
        library,
        skills,
        lab_strategies(cfg)[job.strategy],
        lab_condition(cfg, job.condition),
        job.sequences,
        cfg.lab.tests,
        ex,
    )
    wall = round(time.perf_counter() - t0, 2)
    # wall_s is kept with the result (what the study benchmark breaks its time down by); no
    # analysis reads it, so a resumed study's numbers do not depend on it.
    result = {
        "seed": seed,
        "skills": skills,
        "success": res["success"],
        "mean_actions_to_success": res["mean_actions_to_success"],
        "example_trace": res["traces"][0] if res["traces"] else [],
        # every test sequence's skills and outcome: what the close claim's line reads (which
        # first skills leave the toy where no sequence retrieves it; study/analysis.py)
        "tests": [
            {"skills": [s["chosen"] for s in t], "retrieved": bool(t and t[-1]["reward"] > 0)}
            for t in res["traces"]
        ],
        "wall_s": wall,
    }
    return Ran(seed, job.key(), result, wall)


def free_play_trials(cfg: Config, events_: int) -> int:
    """About how many trials one infant's free play takes (its refocuses taken at half their
    limit): what the progress bar weighs a library by, against a lab job's trials, so that its
    time left holds from the first minutes, before any infant has finished."""
    L, S, conds = cfg.learning, cfg.learning.search, len(cfg.conditions)
    # A curtailed check mostly settles in its first round (a skill short of the threshold).
    check = L.competence.runs // L.competence.check_rounds
    # A primitive a posture, each update its samples and the mean (one run each, more where
    # the posture produced the event: about half of them) and a share of a check; it stops once
    # competent, flat or silent, at about half its updates, refocuses included (the paper
    # infants: 12,390 trials an infant against this estimate's 13,539).
    update = (S.samples + 1) * (1 + L.focus.repeats / 2) + S.check_runs / S.check_every
    focus = conds * S.updates / 2 * update + check
    # R from `close` (one start, repeated) and the hooked starts; P from the far conditions.
    samples = L.extrinsic.samples or L.search.samples
    starts = L.practice.single_condition_repeats + len(cfg.hooked_starts) + conds - 1
    extrinsic = L.extrinsic.updates * samples * starts
    # R after each event skill: a primitive on its ends, stopping at about half its updates.
    X = L.extrinsic
    after = X.after_updates / 2 * (S.samples * X.after_runs + S.check_runs / S.check_every)
    return int(
        L.explore.trials
        + events_ * focus
        + extrinsic
        + events_ * after
        + (events_ + 2) * conds * L.affordance.repeats * (1 + events_)
    )


# The share of a job's test actions that are its own when another job of its bundle ran
# before it (the rest that one's already did): on the paper infants seeds 0 and 3, all skills,
# close and far, a third (385 of the 1,155 actions of trial and error and planning 0-50 were
# repeats).
OWN_TESTS_AFTER_ANOTHER = 1 / 3


def lab_job_trials(cfg: Config, job: LabJob, after_another: bool = False) -> float:
    """About how many real actions a lab job runs: its tests (with `after_another`, the share
    of them another job of its bundle has not already run) and trial and error's sequences."""
    tests = cfg.lab.tests * (OWN_TESTS_AFTER_ANOTHER if after_another else 1.0)
    learning = job.sequences if job.strategy != "planning" else 0
    return max(1.0, (tests + learning) * cfg.lab.max_actions / 2)


def bundle_trials(cfg: Config, bundle: tuple[LabJob, ...]) -> dict[str, int]:
    """{job key: its expected trials} for a bundle's jobs, run in their order."""
    return {j.key(): round(lab_job_trials(cfg, j, i > 0)) for i, j in enumerate(bundle)}


def run_study(
    cfg: Config,
    cells: list[Cell],
    store: RunStore,
    make_executor,
    detectors: dict,
    progress: events.Progress | None = None,
    shipped: bool = True,
) -> dict[tuple[int, str], dict]:
    """Runs what the store does not hold yet: first the missing libraries (from the shipped
    set where it holds them under the same key, with `shipped`), then the missing lab jobs in
    their bundles (`bundles`: many small tasks keep every worker busy; the heaviest go first).
    -> {(seed, job key): result} for every cell."""
    progress = progress or events.ignore
    names = tuple(sorted(detectors))
    data = cfg.model_dump(mode="json")
    jobs_by_seed: dict[int, dict[str, LabJob]] = {}
    for cell in cells:
        jobs_by_seed.setdefault(cell.seed, {})[cell.job.key()] = cell.job
    lib_keys = {seed: library_key(cfg, seed, names) for seed in jobs_by_seed}
    result_keys = {
        (seed, jk): lab_result_key(cfg, lib_keys[seed], jk)
        for seed, jobs in jobs_by_seed.items()
        for jk in jobs
    }
    stored = store.lab_results(result_keys.values())
    pending = {
        seed: [job for jk, job in jobs.items() if result_keys[(seed, jk)] not in stored]
        for seed, jobs in sorted(jobs_by_seed.items())
    }
    pending = {seed: jobs for seed, jobs in pending.items() if jobs}
    libraries = known_libraries(
        store, {seed: lib_keys[seed] for seed in pending}, shipped, progress
    )
    to_learn = [seed for seed, lib in libraries.items() if lib is None]
    per_library = free_play_trials(cfg, len(names))
    # each lab job's expected trials, in the bundle it will run in (for an infant still to
    # learn, as if it found every event)
    expected = {
        (seed, key): w
        for seed, jobs in pending.items()
        for bundle in bundles(jobs, libraries[seed])
        for key, w in bundle_trials(cfg, bundle).items()
    }
    weight = len(to_learn) * per_library + sum(expected.values())
    progress(
        events.StudyStarted(
            len(to_learn) + sum(map(len, pending.values())),
            len(jobs_by_seed),
            len(jobs_by_seed) - len(pending),
            weight,
        )
    )
    if not pending:
        return {key: stored[rk] for key, rk in result_keys.items()}
    left = {seed: len(jobs) for seed, jobs in pending.items()}
    with make_executor() as ex:
        libraries.update(_learn(cfg, to_learn, store, ex, names, progress))

        tasks = sorted(  # the heaviest first, so that no long one is last
            (
                Task(data, seed, names, libraries[seed], bundle)
                for seed, jobs in pending.items()
                for bundle in bundles(jobs, libraries[seed])
            ),
            key=lambda t: -sum(bundle_trials(cfg, t.jobs).values()),
        )
        for ran in ex.imap_unordered(run_task, tasks):  # one bundle: one infant's jobs
            done = {result_keys[(out.seed, out.job)]: (out.job, out.result) for out in ran}
            store.put_infant(lib_keys[ran[0].seed], None, done)
            stored.update({key: result for key, (_, result) in done.items()})
            for out in ran:
                left[out.seed] -= 1
                progress(
                    events.JobDone(
                        out.seed,
                        out.job,
                        out.wall_s,
                        left[out.seed] == 0,
                        expected[(out.seed, out.job)],
                    )
                )
    return {key: stored[rk] for key, rk in result_keys.items()}


def _learn(
    cfg: Config,
    seeds: list[int],
    store: RunStore,
    ex,
    names: tuple[str, ...],
    progress: events.Progress,
) -> dict[int, SkillLibrary]:
    """Free play of these infants, whole infants side by side on the workers, each stored as it
    finishes (`RunStore.keep_library`); their trials so far reported meanwhile (TrialNotes)."""
    data, out_libs, weight = cfg.model_dump(mode="json"), {}, free_play_trials(cfg, len(names))
    notes = TrialNotes(store.root, progress)
    try:
        tasks = [Task(data, seed, names, note=notes.path(seed)) for seed in seeds]
        for out in ex.imap_unordered(run_task, tasks):
            out_libs[out.seed] = store.keep_library(library_key(cfg, out.seed, names), out.library)
            notes.finished(out.seed)  # its trials now count in the library's weight
            progress(events.TrialsRunning(*notes.running()))
            progress(events.LibraryLearned(out.seed, out.wall_s, weight, out.library.trials))
    finally:
        notes.close()
    return out_libs


def shipped_libraries(keys: dict[int, str], progress: events.Progress) -> dict[int, SkillLibrary]:
    """{seed: library key} -> those the shipped set holds under the same key
    (study/shipped.py), reported with the seeds it holds under other keys (learned instead)."""
    found, stale = ship.lookup(keys)
    if found or stale:
        progress(events.ShippedLibraries(tuple(sorted(found)), tuple(sorted(stale))))
    return found


def known_libraries(
    store: RunStore, keys: dict[int, str], shipped: bool, progress: events.Progress
) -> dict[int, SkillLibrary | None]:
    """{seed: library key} -> the libraries the store holds and, with `shipped`, those the
    shipped set holds (`shipped_libraries`); None for the rest."""
    libraries = {seed: store.get_library(key) for seed, key in keys.items()}
    if shipped:
        missing = {seed: keys[seed] for seed, lib in libraries.items() if lib is None}
        libraries.update(shipped_libraries(missing, progress))
    return libraries


def ensure_libraries(
    cfg: Config,
    seeds: list[int],
    store: RunStore,
    make_executor,
    detectors: dict,
    progress: events.Progress | None = None,
    shipped: bool = True,
) -> dict[int, SkillLibrary]:
    """The infants' libraries: from the store or the shipped set (`known_libraries`), the
    missing ones learned whole, side by side on the workers. -> {seed: library}"""
    progress = progress or events.ignore
    names = tuple(sorted(detectors))
    keys = {seed: library_key(cfg, seed, names) for seed in seeds}
    libraries = known_libraries(store, keys, shipped, progress)
    to_learn = [seed for seed, lib in libraries.items() if lib is None]
    progress(
        events.StudyStarted(
            len(to_learn),
            len(seeds),
            len(seeds) - len(to_learn),
            len(to_learn) * free_play_trials(cfg, len(names)),
        )
    )
    if to_learn:
        with make_executor() as ex:
            libraries.update(_learn(cfg, to_learn, store, ex, names, progress))
    return libraries


def ensure_library(
    cfg: Config,
    seed: int,
    detectors: dict,
    store: RunStore,
    make_executor,
    progress: events.Progress | None = None,
    shipped: bool = True,
) -> tuple[SkillLibrary, str]:
    """One infant's library: from the store or the shipped set (`shipped_libraries`), else
    learned here, its trials spread over the workers (free play's own progress), and stored.
    -> (library, where it came from: "store", "shipped", or "" when learned here)"""
    from tooluse_cli.phases.free_play import FreePlay

    key = library_key(cfg, seed, detectors)
    found = store.get_library(key)
    if found is not None:
        return found, "store"
    if shipped:
        found = shipped_libraries({seed: key}, progress or events.ignore).get(seed)
        if found is not None:
            return found, "shipped"
    with make_executor() as ex:
        library = FreePlay(cfg, seed, detectors, ex, progress).run()
    return store.keep_library(key, library), ""
