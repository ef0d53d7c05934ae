"""iCub right-arm kinematics (numpy only): the DH chain, Table I and the rake mount.

The chain is iCub v2's published right arm in standard DH, H = Rz(q + offset) Tz(d) Tx(a) Rx(alpha),
with the torso fixed at zero. `forward_kinematics` is the reference the SDF model is generated from
and tested against; it is also cheap enough to predict tool-tip paths without simulating.

Frames: iCub's root frame has x backwards, y right, z up. The world frame W used everywhere else
has x forward (North, away from the robot), y left, z up, and its origin on the table top below
the root (see `root_in_world`).
"""

from __future__ import annotations

import numpy as np

DEG = np.pi / 180.0

JOINT_NAMES = (
    "shoulder_pitch",
    "shoulder_roll",
    "shoulder_yaw",
    "elbow",
    "wrist_prosup",
    "wrist_pitch",
    "wrist_yaw",
)
# Paper Table I (degrees): J1..J7 ranges and home posture.
TABLE_I_MIN_DEG = np.array([-60.0, 30.0, -20.0, 0.0, -30.0, -60.0, -20.0])
TABLE_I_MAX_DEG = np.array([0.0, 90.0, 40.0, 60.0, 30.0, 0.0, 20.0])
TABLE_I_HOME_DEG = np.array([0.0, 30.0, 0.0, 40.0, 0.0, 0.0, 0.0])
Q_MIN = TABLE_I_MIN_DEG * DEG
Q_MAX = TABLE_I_MAX_DEG * DEG
Q_HOME = TABLE_I_HOME_DEG * DEG

# iCub's base transform (root -> first torso DH frame).
H_BASE = np.array([[0, -1, 0, 0], [0, 0, -1, 0], [1, 0, 0, 0], [0, 0, 0, 1.0]])
# (a, d, alpha, offset) rows.
TORSO_DH = (
    (0.032, 0.0, np.pi / 2, 0.0),
    (0.0, -0.0055, np.pi / 2, -np.pi / 2),
    (-0.0233647, -0.1433, np.pi / 2, -105 * DEG),
)
ARM_DH = (
    (0.0, -0.10774, np.pi / 2, -np.pi / 2),  # shoulder pitch
    (0.0, 0.0, -np.pi / 2, -np.pi / 2),  # shoulder roll
    (-0.015, -0.15228, -np.pi / 2, -105 * DEG),  # shoulder yaw
    (0.015, 0.0, np.pi / 2, 0.0),  # elbow
    (0.0, -0.1413, np.pi / 2, -np.pi / 2),  # wrist pro-supination
    (0.0, 0.0, np.pi / 2, np.pi / 2),  # wrist pitch
    (0.0625, 0.02598, 0.0, np.pi),  # wrist yaw
)
# iCub simulator link masses (kg) of the bodies each arm joint moves.
LINK_MASSES = (0.10, 0.10, 1.16, 0.05, 0.49, 0.05, 0.19)  # upper arm, forearm, hand

# The rake is held along the hand's x axis; rotated 135 deg about it so that its blade hangs
# (nearly) vertically over the part of the table the rake can reach (searched over Table I).
RAKE_MOUNT_ROLL = 135 * DEG

# iCub root -> world: rotate pi about z (x forward, y left); root sits this high above the table.
ROOT_HEIGHT_ABOVE_TABLE = 0.13


def dh(a: float, d: float, alpha: float, theta: float) -> np.ndarray:
    """Homogeneous transform of one standard-DH row."""
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array(
        [
            [ct, -st * ca, st * sa, a * ct],
            [st, ct * ca, -ct * sa, a * st],
            [0.0, sa, ca, d],
            [0.0, 0.0, 0.0, 1.0],
        ]
    )


def root_in_world() -> np.ndarray:
    """X_W_root: the iCub root frame expressed in the world frame."""
    X = np.diag([-1.0, -1.0, 1.0, 1.0])
    X[2, 3] = ROOT_HEIGHT_ABOVE_TABLE
    return X


def torso_end() -> np.ndarray:
    """X_root_T: the fixed frame the first arm joint rotates about (its z axis)."""
    X = H_BASE.copy()
    for a, d, alpha, offset in TORSO_DH:
        X = X @ dh(a, d, alpha, offset)
    return X


def forward_kinematics(q: np.ndarray) -> list[np.ndarray]:
    """Poses X_root_Li of the seven arm links (DH frames 1..7) for joint angles q (rad, (7,))."""
    X = torso_end()
    frames = []
    for (a, d, alpha, offset), qi in zip(ARM_DH, np.asarray(q, float)):
        X = X @ dh(a, d, alpha, qi + offset)
        frames.append(X)
    return frames


def rake_mount() -> np.ndarray:
    """X_hand_rake: the rake frame (x along the stick, z away from the blade) in the hand frame."""
    c, s = np.cos(RAKE_MOUNT_ROLL), np.sin(RAKE_MOUNT_ROLL)
    X = np.eye(4)
    X[1:3, 1:3] = [[c, -s], [s, c]]
    return X


def rake_in_world(q: np.ndarray) -> np.ndarray:
    """X_W_rake for joint angles q."""
    return root_in_world() @ forward_kinematics(q)[-1] @ rake_mount()


def clip_to_range(q: np.ndarray) -> np.ndarray:
    """Clip joint angles (rad; (7,) or (7, T)) into Table I."""
    q = np.asarray(q, float)
    lo, hi = (Q_MIN, Q_MAX) if q.ndim == 1 else (Q_MIN[:, None], Q_MAX[:, None])
    return np.clip(q, lo, hi)
