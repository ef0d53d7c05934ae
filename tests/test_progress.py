"""Progress without a terminal (a script, CI, a log): lines at milestones and a heartbeat."""

import io
import time

from rich.console import Console

from tooluse_cli import events, progress


def test_without_a_terminal_milestones_print_and_a_heartbeat_fills_the_silence(monkeypatch):
    monkeypatch.setattr(progress, "HEARTBEAT_S", 1.0)
    out = Console(file=io.StringIO(), force_terminal=False, width=200)
    with progress.study_progress(out, "compare") as update:
        update(events.StudyStarted(3, 2, 0, 100))
        time.sleep(2.5)  # an infant learning, no event
        update(events.LibraryLearned(0, 2.0, 50))
        # a job soon after (not a milestone), then the infant's last job (a milestone)
        update(events.JobDone(0, "planning|0|P,R|far", 0.1, False, 1))
        update(events.JobDone(0, "planning|0|P,R|close", 0.1, True, 1))
    lines = out.file.getvalue().splitlines()
    assert lines[0].startswith("compare [0:00:00] to do: 100 expected trials for 2 of 2 infants")
    assert any("working: to do" in line for line in lines[1:3]), lines
    assert any(
        "infant 0 learned in 2 s; trials 50 of ~100 expected, libraries learned 1" in line
        and "left" in line
        for line in lines
    )
    jobs = [line for line in lines if "done (infant 0" in line]
    assert len(jobs) == 1 and "lab job 2 done" in jobs[0] and "infants done 1/2" in jobs[0], lines


def test_on_a_terminal_the_bar_draws_and_no_lines_are_printed():
    out = Console(file=io.StringIO(), force_terminal=True, width=100)
    with progress.study_progress(out, "compare") as update:
        update(events.StudyStarted(3, 2, 0, 100))
    assert "to do:" not in out.file.getvalue() and "compare" in out.file.getvalue()


def test_the_trials_of_infants_still_learning_move_the_lines_and_the_time_left(monkeypatch):
    """Between finished units a study reports the trials its infants have run so far (their
    workers' notes): each line says trials done of expected, and the time left is estimated
    again from them."""
    monkeypatch.setattr(progress, "LINE_EVERY_S", 0.0)
    out = Console(file=io.StringIO(), force_terminal=False, width=200)
    with progress.study_progress(out, "compare") as update:
        update(events.StudyStarted(2, 2, 0, 1000))
        time.sleep(1.1)  # the time left is said from a second on
        update(events.TrialsRunning(100, 2))
        time.sleep(0.1)
        update(events.TrialsRunning(400, 2))
        # an infant finishes: the runner reports the one still learning, then the library
        update(events.TrialsRunning(150, 1))
        update(events.LibraryLearned(0, 5.0, 500))
    lines = out.file.getvalue().splitlines()
    running = [line for line in lines if "2 infants in free play" in line]
    assert "trials 100 of ~1000 expected" in running[0] and "trials 400 of" in running[1]
    left = [int(line.rsplit("about ", 1)[1].split()[0].replace(":", "")) for line in running]
    assert left[1] < left[0]  # 4x the trials in about the same time: less left
    (learned,) = [line for line in lines if "infant 0 learned" in line]
    assert "trials 650 of ~1000 expected" in learned  # its weight and the other's notes


def test_a_finished_library_counts_its_real_trials_and_the_total_follows(monkeypatch):
    """An infant's free play is weighed by an estimate (runner.free_play_trials) until it
    finishes; then its real trials replace the estimate in what is done and in the total, so
    the lab's share of the time left is what the work has really cost so far."""
    monkeypatch.setattr(progress, "LINE_EVERY_S", 0.0)
    out = Console(file=io.StringIO(), force_terminal=False, width=200)
    with progress.study_progress(out, "compare") as update:
        update(events.StudyStarted(3, 2, 0, 1100))  # two infants of 500 expected, a job of 100
        update(events.LibraryLearned(0, 5.0, 500, 600))
        update(events.LibraryLearned(1, 5.0, 500, 450))
    lines = out.file.getvalue().splitlines()
    assert any("trials 600 of ~1200 expected" in line for line in lines), lines
    assert any("trials 1050 of ~1150 expected" in line for line in lines), lines


def test_workers_notes_add_up_and_are_gone_when_the_study_is(tmp_path, monkeypatch):
    from tooluse_cli.study import runner

    monkeypatch.setattr(runner, "NOTE_EVERY_S", 0.0)
    monkeypatch.setattr(runner, "WATCH_EVERY_S", 0.05)
    seen = []
    notes = runner.TrialNotes(tmp_path, seen.append)
    other = runner.TrialNotes(tmp_path, lambda e: None)  # a second command on the same store
    for seed, trials in ((0, 120), (1, 80)):
        note = runner._NoteTrials(notes.path(seed))
        note(events.Explored(1, 10, (), trials - 1))
        note(events.SearchUpdate("S", 1, 6, trials))
    runner._NoteTrials(other.path(0))(events.Explored(1, 10, (), 999))
    assert notes.running() == (200, 2) and other.running() == (999, 1)
    time.sleep(0.3)
    notes.finished(0)
    assert notes.running() == (80, 1)
    notes.close()
    other.close()
    assert events.TrialsRunning(200, 2) in seen
    assert not (tmp_path / "progress").exists() or not any((tmp_path / "progress").iterdir())
