"""The installed `tooluse` command, run as a user runs it."""

import json
import os
import subprocess
import sys

import cv2
import pytest

pytestmark = pytest.mark.sim  # every test here runs Drake or the CLI (tests/conftest.py)


def tooluse(*args, env=None):
    return subprocess.run(
        [sys.executable, "-m", "tooluse_cli", *args],
        capture_output=True,
        text=True,
        env={**os.environ, "COLUMNS": "120", **(env or {})},
        timeout=300,
    )


def test_help_lists_the_commands():
    out = tooluse("--help")
    assert out.returncode == 0
    for cmd in ("explore", "test-lab", "longitudinal", "compare", "scene", "plugins"):
        assert cmd in out.stdout


def test_scene_writes_pictures_and_json(tmp_path):
    out = tooluse("scene", "--out", str(tmp_path))
    assert out.returncode == 0, out.stderr
    summary = json.loads((tmp_path / "scene.json").read_text())
    assert set(summary["conditions"]) == {"close", "far_near_above", "far_above", "far_side"}
    for name, c in summary["conditions"].items():
        for suffix in ("", "-filtered"):
            img = cv2.imread(str(tmp_path / f"{name}{suffix}.png"))
            assert img.shape == (120, 160, 3)
        assert c["mask_pixels"]["toy"] > 0 and c["mask_pixels"]["area"] > 0
        assert len(c["toy_position"]) == 3 and len(c["tool_tip_position"]) == 3
    assert cv2.imread(str(tmp_path / "overview.png")).shape == (480, 640, 3)
    assert summary["versions"]["drake"] and summary["config"]["camera"]["width"] == 160
    # the close condition's tip is behind the toy and near it; the far ones are not
    c = summary["conditions"]["close"]
    gap = c["tool_tip_position"][0] - c["toy_position"][0]
    assert 0.025 < gap < 0.05


@pytest.mark.parametrize(
    "args, message",
    [
        (("scene", "--set", "camera.widht=10"), "unknown key `camera.widht`"),
        (("scene", "--profile", "fast"), "unknown profile 'fast'"),
        (
            ("compare", "--infant-data", "/nonexistent/infants.csv"),
            "infant data /nonexistent/infants.csv: No such file",
        ),
        # the first `close` posture, whose blade was inside the table and the toy
        (
            (
                "explore",
                "--seed",
                "0",
                "--set",
                "conditions.close.posture_deg=[-41.6, 30.8, 13.6, 29.2, -2.3, -5.4, 5.9]",
            ),
            "condition 'close' starts with the robot 15.0 mm inside the table",
        ),
        (
            ("test-lab", "--seed", "0", "--set", "conditions.close.toy_xy=[0.59, -0.28]"),
            "condition 'close' starts with the robot",
        ),
    ],
)
def test_bad_input_is_one_line_and_exit_2(args, message):
    out = tooluse(*args)
    assert out.returncode == 2
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], out.stderr


def test_unwritable_output_dir(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    out = tooluse("scene", "--out", str(blocker / "sub"))
    assert out.returncode == 2 and "not writable" in out.stderr


def test_plugins_lists_the_builtin_detector():
    out = tooluse("plugins")
    assert out.returncode == 0
    assert "change_events" in out.stdout and "tooluse_event_detectors" in out.stdout
