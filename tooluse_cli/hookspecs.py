"""Hook specifications: the only place that defines what a `tooluse` plugin can provide.

Plugins implement hooks with the public marker `tooluse_cli.hookimpl`, are found through the
`tooluse` entry-point group, and are called with keyword arguments only. See docs/plugins.md.
"""
from __future__ import annotations

import pluggy

PROJECT = "tooluse"
hookspec = pluggy.HookspecMarker(PROJECT)
hookimpl = pluggy.HookimplMarker(PROJECT)


@hookspec
def tooluse_event_detectors(config):
    """Return the IM-event detectors this plugin contributes (a list).

    Each detector has a unique ``name`` (the skill its event drives, e.g. ``"N"``), a one-line
    ``description``, and ``detect(change) -> bool`` taking a
    `tooluse_cli.perception.change.ChangeObservation` (the toy masks of the change images
    before and after an action, their distance, the centroid shift and the residual). ``config``
    is the resolved `tooluse_cli.config.Config`. Optionally ``score(change) -> float`` (higher
    is better) shapes the cost PI^BB minimises while the skill is learned; without it the change
    distance is used. An infant detects the events of the detectors it is given; a detected,
    not yet learned event makes it focus and learn that skill.
    """
