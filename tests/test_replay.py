"""`tooluse replay`: one real execution written as a Meshcat HTML animation and a camera GIF;
the HTML, opened from disk in headless Chromium, draws the scene (not a blank page)."""

import json
import os
import shutil
import subprocess

import numpy as np
import pytest

from tests.settings import TINY
from tests.test_cli import tooluse

pytestmark = pytest.mark.sim  # every test here runs Drake or the CLI (tests/conftest.py)


@pytest.fixture(scope="module")
def replayed(tiny_library, tiny_cfg, tmp_path_factory):
    root = tmp_path_factory.mktemp("replay")
    tiny_library.save(root / "lib")
    sets = [a for s in TINY for a in ("--set", s)]
    out = tooluse(
        "replay",
        "--library",
        str(root / "lib"),
        "--skill",
        "R",
        "--condition",
        "close",
        "--noise-run",
        "0",
        "--out",
        str(root / "out"),
        *sets,
    )
    assert out.returncode == 0, out.stderr
    assert out.stderr.strip() == "", out.stderr  # no log chatter
    return root / "out", out.stdout, tiny_cfg


def test_replay_writes_the_animation_the_film_and_the_outcome(replayed):
    from PIL import Image

    out, stdout, cfg = replayed
    rec = json.loads((out / "replay.json").read_text())
    frames = int(round(cfg.trial.duration / cfg.physics.record_period)) + 1
    assert rec["replayed"] == "R" and rec["condition"] == "close" and rec["frames"] == frames
    assert isinstance(rec["success"], bool) and "R from close: " in stdout
    html = (out / "replay.html").read_text()
    assert len(html) > 1_000_000 and "meshcat" in html.lower()  # self-contained: JS inline
    gif = Image.open(out / "camera.gif")
    assert gif.n_frames == frames
    first, last = np.asarray(gif.convert("RGB")), None
    gif.seek(frames - 1)
    last = np.asarray(gif.convert("RGB"))
    assert first.shape[0] > cfg.camera.height * 2 and not np.array_equal(
        first, last
    )  # the arm moved


def _browser():
    return shutil.which("chromium") or shutil.which("chromium-browser")


def _screenshot(page, shot, tmp_path, attempts=3):
    """Chromium's headless screenshot, judged by the file it writes: under --virtual-time-budget
    Chromium now and then hangs before or after writing it (a known headless fault), so a hung
    run is killed and, if it left no whole PNG, run again with a fresh profile."""
    from PIL import Image

    for attempt in range(attempts):
        proc = subprocess.Popen(
            [
                _browser(),
                "--headless=new",
                "--no-sandbox",
                "--use-angle=swiftshader",
                "--enable-unsafe-swiftshader",
                "--window-size=800,600",
                "--virtual-time-budget=8000",
                f"--user-data-dir={tmp_path / f'profile{attempt}'}",
                f"--screenshot={shot}",
                page.as_uri(),
            ],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            start_new_session=True,
        )
        try:
            proc.wait(timeout=90)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, 9)
            proc.wait()
        try:
            with Image.open(shot) as im:
                im.load()  # a whole PNG, not one cut off by the kill
            return
        except (OSError, SyntaxError):
            shot.unlink(missing_ok=True)
    pytest.fail(f"Chromium wrote no screenshot of {page} in {attempts} tries")


@pytest.mark.skipif(
    not _browser() and not os.environ.get("TOOLUSE_REQUIRE_BROWSER"),
    reason="no Chromium here (.ci/run installs Debian's)",
)
def test_the_replay_page_draws_the_scene_in_a_browser(replayed, tmp_path):
    from PIL import Image

    out, _, _ = replayed
    assert _browser(), "TOOLUSE_REQUIRE_BROWSER is set but Chromium is not installed"
    shot = tmp_path / "shot.png"
    _screenshot(out / "replay.html", shot, tmp_path)
    a = np.asarray(Image.open(shot).convert("RGB")).astype(int)
    r, g, b = a[..., 0], a[..., 1], a[..., 2]
    red = ((r > 150) & (g < 80) & (b < 80)).sum()  # the toy
    blue = ((b > 150) & (r < 80) & (g < 80)).sum()  # the retrieval area
    grey = ((abs(r - g) < 12) & (abs(g - b) < 12) & (r > 150) & (r < 235)).sum()  # the arm
    assert red > 50 and blue > 50 and grey > 500, (red, blue, grey)


def test_a_lab_replay_is_the_first_test_sequence_of_test_lab(replayed, tmp_path):
    """--lab films the sequence `test-lab` reports as its example trace (the same stream)."""
    out, _, cfg = replayed
    lib = out.parent / "lib"
    sets = [a for s in TINY for a in ("--set", s)]
    rep = tooluse(
        "replay",
        "--lab",
        "--library",
        str(lib),
        "--sequences",
        "3",
        "--out",
        str(tmp_path / "r"),
        *sets,
    )
    assert rep.returncode == 0, rep.stderr
    lab = tooluse(
        "test-lab",
        "--library",
        str(lib),
        "--condition",
        "far",
        "--sequences",
        "3",
        "--json",
        "--workers",
        "1",
        *sets,
    )
    assert lab.returncode == 0, lab.stderr
    trace = json.loads(lab.stdout)["traces"]["far"][0]
    rec = json.loads((tmp_path / "r" / "replay.json").read_text())
    assert rec["lab"]["steps"] == trace
    per_trial = int(round(cfg.trial.duration / cfg.physics.record_period)) + 1
    assert rec["frames"] == per_trial * len(trace) and rec["success"] == (trace[-1]["reward"] > 0)


def test_meshcat_watching_gives_the_same_numbers(replayed):
    out, _, _ = replayed
    lib = out.parent / "lib"
    args = [
        "test-lab",
        "--library",
        str(lib),
        "--condition",
        "close",
        "--sequences",
        "0",
        "--tests",
        "1",
        "--json",
        *[a for s in TINY for a in ("--set", s)],
    ]
    watched = tooluse(*args, "--meshcat")
    assert watched.returncode == 0, watched.stderr
    assert "watching live at http://localhost:" in watched.stderr
    plain = tooluse(*args, "--workers", "1")
    assert json.loads(watched.stdout)["traces"] == json.loads(plain.stdout)["traces"]
