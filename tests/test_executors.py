"""Spawned workers build their own World and give the same outcome as this process."""
import numpy as np

from tooluse_cli.executors import LocalExecutor, SerialExecutor, worker_world


def _toy_end(condition_and_goal):
    condition, goal = condition_and_goal
    world = worker_world()
    start = world.condition_state(condition)
    q = start.posture[:, None] + (np.asarray(goal) - start.posture)[:, None] * np.linspace(0, 1, 51)
    return world.run_trial(q, start, images=False).end.toy.xyz.tolist()


def test_local_processes_match_serial(cfg):
    jobs = [("close", [-30.0 * np.pi / 180, 0.6, 0.3, 0.4, 0.0, -0.5, 0.0]),
            ("far_side", [-0.2, 0.9, 0.5, 0.8, 0.1, -0.8, -0.2])]
    with LocalExecutor(cfg, workers=2) as ex:
        remote = ex.map(_toy_end, jobs)
    with SerialExecutor(cfg) as ex:
        local = ex.map(_toy_end, jobs)
    assert remote == local
