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
        "infant 0 learned in 2 s; libraries learned 1" in line and "left" in line for line in lines
    )
    jobs = [line for line in lines if "done (infant 0" in line]
    assert len(jobs) == 1 and "lab job 2 done" in jobs[0] and "infants done 1/2" in jobs[0], lines


def test_on_a_terminal_the_bar_draws_and_no_lines_are_printed():
    out = Console(file=io.StringIO(), force_terminal=True, width=100)
    with progress.study_progress(out, "compare") as update:
        update(events.StudyStarted(3, 2, 0, 100))
    assert "to do:" not in out.file.getvalue() and "compare" in out.file.getvalue()
