"""The skill library: what one infant learned in free play, saved as plain data.

`library.json` holds the scalars and tables, `arrays.npz` (no pickles) the arrays. Loading
validates both, so a corrupt or foreign file is an error that says what is wrong."""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import uuid
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from tooluse_cli.errors import UserError
from tooluse_cli.mind.kernel import KernelRegressor
from tooluse_cli.motor.gated import GatedPrimitives

# The library format and the config layout its key is made of (CHANGELOG.md says what each
# bump changed); a library of another schema is not reused.
SCHEMA = "tooluse.skill_library/6"


@dataclass
class Skill:
    name: str
    theta: np.ndarray
    origin: str  # "event" (IM) or "extrinsic" (R, P)
    discovered_at_trial: int | None
    success: dict[str, float]  # condition -> rate under motor noise
    afforded: dict[str, bool]
    affordance: KernelRegressor | None = None
    forward_model: KernelRegressor | None = None
    # Per training row of both regressors: the skill whose end state the execution started
    # from, "" for an initial condition (what `SkillLibrary.restricted` filters on).
    sources: list[str] = field(default_factory=list)
    # Event skills: the best condition's rate on the check that kept it (competence-based
    # inhibition, phases/free_play/focus.py); None when no check was run.
    competence: float | None = None
    # R: one DMP per kind of practice start, run by the start, and one after each skill whose
    # ends it practised from (motor/gated.py); theta is then the first primitive's (from
    # `close`). None: theta alone.
    gate: GatedPrimitives | None = None

    @property
    def parameters(self):
        """What an execution runs: theta, or the gated primitives (phases/rollouts.skill_job)."""
        return self.gate if self.gate is not None else self.theta

    def __post_init__(self):
        if not self.sources and self.affordance is not None:  # all from initial conditions
            self.sources = [""] * len(self.affordance.inputs)


def _gate(arrays: dict, name: str) -> GatedPrimitives:
    """A skill's stored gated primitives (R's primitives after skills among them)."""
    after = f"gate/{name}/after/"
    skills = sorted({k[len(after) :].split("/")[0] for k in arrays if k.startswith(after)})
    return GatedPrimitives(
        arrays[f"gate/{name}/postures"],
        arrays[f"gate/{name}/thetas"],
        {x: _gate(arrays, f"{name}/after/{x}") for x in skills},
    )


def _gate_arrays(gate: GatedPrimitives, at: str) -> dict[str, np.ndarray]:
    """A gate's arrays under `at` ("gate/<skill>"), the gates after skills under it."""
    arrays = {f"{at}/postures": gate.postures, f"{at}/thetas": gate.thetas}
    for x, after in gate.after.items():
        arrays |= _gate_arrays(after, f"{at}/after/{x}")
    return arrays


@dataclass
class SkillLibrary:
    seed: int
    detectors: list[str]
    skills: dict[str, Skill]
    missing: list[str]  # detected events never found within the budget
    event_log: list[dict[str, Any]]
    trials: int
    wall_s: float
    condition_images: dict[str, np.ndarray]  # abstraction of each initial condition
    exploration_tips: dict[str, np.ndarray]  # condition -> (n, K, 3) tool-tip paths
    provenance: dict[str, Any] = field(default_factory=dict)
    affordance_threshold: float = 0.5
    diverged_trials: int = 0  # trials whose physics diverged, void (phases/rollouts.run_dmp)
    # Where the trials went: {part of free play: trials} (Practice.spent); they sum to trials.
    trials_by_part: dict[str, int] = field(default_factory=dict)

    def update_afforded(self) -> None:
        """Which conditions afford each skill: its affordance on the condition's image."""
        for s in self.skills.values():
            s.afforded = {
                c: bool(s.affordance.predict(img.ravel())[0] > self.affordance_threshold)
                for c, img in self.condition_images.items()
            }

    def restricted(self, skills) -> "SkillLibrary":
        """This infant as if it had only `skills`: the same parameters, affordances and forward
        models learned only from the executions those skills produced (free play is separable
        by event class, phases/free_play), R's primitives after the skills it keeps, detectors
        reduced to the kept event skills'."""
        keep = set(skills)
        unknown = sorted(keep - set(self.skills))
        if unknown:
            raise UserError(
                f"the skill library (infant {self.seed}) lacks skill {unknown[0]!r} "
                f"(it has: {', '.join(sorted(self.skills))})"
            )
        out = {}
        for name in sorted(keep):
            s = self.skills[name]
            rows = [i for i, src in enumerate(s.sources) if src == "" or src in keep]
            aff, fm = s.affordance, s.forward_model
            out[name] = dataclasses.replace(
                s,
                gate=s.gate.restricted(keep) if s.gate is not None else None,
                success=dict(s.success),
                afforded={},
                affordance=KernelRegressor(aff.inputs[rows], aff.targets[rows], aff.bandwidth),
                forward_model=KernelRegressor(fm.inputs[rows], fm.targets[rows], fm.bandwidth),
                sources=[s.sources[i] for i in rows],
            )
        detectors = [d for d in self.detectors if d in keep]
        log = []
        for entry in self.event_log:
            events = [e for e in entry["events"] if e in keep]
            if events:
                log.append(
                    {
                        **entry,
                        "events": events,
                        "novel": [e for e in entry["novel"] if e in keep],
                        **(
                            {
                                "competence": {
                                    e: v for e, v in entry["competence"].items() if e in keep
                                }
                            }
                            if "competence" in entry
                            else {}
                        ),
                    }
                )
        lib = dataclasses.replace(
            self,
            detectors=detectors,
            skills=out,
            missing=[m for m in self.missing if m in keep],
            event_log=log,
        )
        lib.update_afforded()
        return lib

    def for_detectors(self, detectors) -> "SkillLibrary":
        """The infant with only these IM-event detectors: their learned skills plus R and P."""
        unknown = [d for d in detectors if d not in self.detectors]
        if unknown:
            raise UserError(
                f"the skill library (infant {self.seed}) was not learned with "
                f"detector {unknown[0]!r} (it has: {', '.join(self.detectors)})"
            )
        return self.restricted(
            [n for n, s in self.skills.items() if s.origin == "extrinsic" or n in detectors]
        )

    # ------------------------------------------------------------------- I/O --
    def arrays(self) -> dict[str, np.ndarray]:
        """Everything learned that is an array, by name: what `arrays.npz` holds."""
        arrays: dict[str, np.ndarray] = {}
        for name, s in self.skills.items():
            arrays[f"theta/{name}"] = s.theta
            if s.gate is not None:
                arrays |= _gate_arrays(s.gate, f"gate/{name}")
            for kind, model in (("affordance", s.affordance), ("forward_model", s.forward_model)):
                if model is not None:
                    arrays[f"{kind}/{name}/inputs"] = model.inputs
                    arrays[f"{kind}/{name}/targets"] = model.targets
        for c, img in self.condition_images.items():
            arrays[f"condition_image/{c}"] = img
        for c, tips in self.exploration_tips.items():
            arrays[f"exploration_tips/{c}"] = tips
        return arrays

    def fingerprint(self) -> str:
        """sha256 over every array learned (names, dtypes, shapes, bytes): two libraries with
        the same fingerprint hold the same parameters, affordances and forward models bit for
        bit (what `tooluse verify` compares between two explore summaries)."""
        h = hashlib.sha256()
        for name, a in sorted(self.arrays().items()):
            a = np.ascontiguousarray(a)
            h.update(f"{name}|{a.dtype.str}|{a.shape}|".encode())
            h.update(a.tobytes())
        return h.hexdigest()

    def save(self, directory: Path) -> None:
        directory.mkdir(parents=True, exist_ok=True)
        arrays = self.arrays()
        skills = {}
        for name, s in self.skills.items():
            skills[name] = {
                "origin": s.origin,
                "discovered_at_trial": s.discovered_at_trial,
                "success": s.success,
                "afforded": s.afforded,
                "bandwidth": s.affordance.bandwidth if s.affordance else None,
                "sources": s.sources,
                "competence": s.competence,
            }
        meta = {
            "schema": SCHEMA,
            "seed": self.seed,
            "detectors": self.detectors,
            "skills": skills,
            "missing": self.missing,
            "event_log": self.event_log,
            "trials": self.trials,
            "wall_s": self.wall_s,
            "provenance": self.provenance,
            "affordance_threshold": self.affordance_threshold,
            "diverged_trials": self.diverged_trials,
            "trials_by_part": self.trials_by_part,
        }
        # Temporary names of this writer's own: two commands storing one infant at once must
        # not rename each other's half-written files (the store also locks the key).
        tag = f"{os.getpid()}-{uuid.uuid4().hex[:8]}"
        tmp_npz, tmp_json = (
            directory / f"arrays.{tag}.tmp.npz",
            directory / f"library.{tag}.tmp.json",
        )
        np.savez_compressed(tmp_npz, **arrays)
        tmp_json.write_text(json.dumps(meta, indent=1) + "\n")
        tmp_npz.replace(directory / "arrays.npz")  # the json last: it marks completeness
        tmp_json.replace(directory / "library.json")

    @classmethod
    def load(cls, directory: Path) -> "SkillLibrary":
        try:
            meta = json.loads((directory / "library.json").read_text())
            with np.load(directory / "arrays.npz", allow_pickle=False) as z:
                arrays = {k: z[k] for k in z.files}
        except FileNotFoundError:
            raise UserError(f"no skill library at {directory}") from None
        except (OSError, ValueError, RecursionError, EOFError, zipfile.BadZipFile) as exc:
            raise UserError(
                f"skill library at {directory} is corrupt: {type(exc).__name__}: "
                f"{' '.join(str(exc).split())[:200]}"
            ) from None
        if not isinstance(meta, dict) or meta.get("schema") != SCHEMA:
            raise UserError(
                f"skill library at {directory} has schema "
                f"{meta.get('schema') if isinstance(meta, dict) else None!r}, expected {SCHEMA!r}"
            )
        try:
            library = cls._from(meta, arrays)
            library.validate()
        except (KeyError, TypeError, ValueError) as exc:  # a bug's AttributeError is not "corrupt"
            raise UserError(
                f"skill library at {directory} is corrupt: missing or bad {exc}"
            ) from None
        return library

    def validate(self) -> None:
        """ValueError unless every part has the shape, type and range the model uses: a
        library that loads is one the lab can run (no NaN affordance, no θ of another size)."""

        def check(ok, what):
            if not ok:
                raise ValueError(what)

        def finite(a, what, ndim):
            check(
                isinstance(a, np.ndarray)
                and a.ndim == ndim
                and a.dtype.kind == "f"
                and np.isfinite(a).all(),
                f"{what} (a finite {ndim}-D float array)",
            )

        check(isinstance(self.seed, int) and self.seed >= 0, "seed")
        check(all(isinstance(d, str) for d in self.detectors), "detectors")
        check(isinstance(self.trials, int) and self.trials >= 0, "trials")
        check(
            isinstance(self.trials_by_part, dict)
            and all(
                isinstance(k, str) and isinstance(v, int) and v >= 0
                for k, v in self.trials_by_part.items()
            )
            and (not self.trials_by_part or sum(self.trials_by_part.values()) == self.trials),
            "trials_by_part (counts that sum to trials)",
        )
        check(0.0 < self.affordance_threshold < 1.0, "affordance_threshold")
        conds = set(self.condition_images)
        check("close" in conds, "condition images (close is missing)")
        shapes = {img.shape for img in self.condition_images.values()}
        for c, img in self.condition_images.items():
            finite(img, f"condition image {c}", 3)
        check(len(shapes) == 1, "condition images (of different shapes)")
        size = int(np.prod(next(iter(shapes))))
        sizes = set()
        for name, s in self.skills.items():
            finite(s.theta, f"theta of {name}", 1)
            sizes.add(s.theta.size)
            check(
                s.theta.size > 7 and (s.theta.size - 7) % 7 == 0,
                f"theta of {name} (7 goals + 7 x basis weights)",
            )
            check(s.origin in ("event", "extrinsic"), f"origin of {name}")
            gates = [(name, s.gate)] if s.gate is not None else []
            gates += [(f"{name} after {x}", g) for x, g in (s.gate.after if gates else {}).items()]
            for what, gate in gates:
                finite(gate.postures, f"gate postures of {what}", 2)
                finite(gate.thetas, f"gate thetas of {what}", 2)
                check(
                    gate.postures.shape[1] == 7
                    and len(gate.postures) == len(gate.thetas)
                    and gate.thetas.shape[1] == s.theta.size,
                    f"gate of {what} (shapes)",
                )
            for x in s.gate.after if gates else ():
                check(x in self.skills and x != name, f"gate of {name} after {x} (no skill)")
            check(
                set(s.success) == conds
                and all(
                    isinstance(v, (int, float)) and 0.0 <= v <= 1.0 for v in s.success.values()
                ),
                f"success rates of {name}",
            )
            check(
                set(s.afforded) == conds and all(isinstance(v, bool) for v in s.afforded.values()),
                f"afforded of {name}",
            )
            check(
                s.competence is None
                or (isinstance(s.competence, (int, float)) and 0 <= s.competence <= 1),
                f"competence of {name}",
            )
            for kind, model in (("affordance", s.affordance), ("forward model", s.forward_model)):
                check(model is not None, f"{kind} of {name} (absent)")
                finite(model.inputs, f"{kind} inputs of {name}", 2)
                finite(model.targets, f"{kind} targets of {name}", 2)
                check(
                    model.inputs.shape[1] == size and len(model.targets) == len(model.inputs),
                    f"{kind} of {name} (rows or image size)",
                )
                check(np.isfinite(model.bandwidth) and model.bandwidth > 0, f"bandwidth of {name}")
            check(
                s.affordance.targets.shape[1] == 1
                and ((s.affordance.targets >= 0) & (s.affordance.targets <= 1)).all(),
                f"affordance targets of {name} (probabilities)",
            )
            check(
                s.forward_model.targets.shape[1] == size,
                f"forward model targets of {name} (images)",
            )
        check(len(sizes) <= 1, "theta sizes (differ between skills)")

    @classmethod
    def _from(cls, meta: dict, arrays: dict) -> "SkillLibrary":
        def model(kind, name, bw):
            key = f"{kind}/{name}/inputs"
            return (
                KernelRegressor(arrays[key], arrays[f"{kind}/{name}/targets"], bw)
                if key in arrays
                else None
            )

        skills = {}
        for name, s in _table(meta["skills"], "skills").items():
            s = _table(s, f"skill {name}")
            bw = s["bandwidth"]
            skills[name] = Skill(
                name=name,
                theta=arrays[f"theta/{name}"],
                origin=s["origin"],
                discovered_at_trial=s["discovered_at_trial"],
                success=dict(s["success"]),
                afforded=dict(s["afforded"]),
                affordance=model("affordance", name, bw),
                forward_model=model("forward_model", name, bw),
                sources=list(s["sources"]),
                competence=s.get("competence"),
                gate=_gate(arrays, name) if f"gate/{name}/postures" in arrays else None,
            )
            rows = len(skills[name].affordance.inputs) if skills[name].affordance else 0
            if len(skills[name].sources) != rows:
                raise ValueError(f"sources of {name} ({len(skills[name].sources)} for {rows} rows)")
        prefix = "condition_image/", "exploration_tips/"
        return cls(
            seed=int(meta["seed"]),
            detectors=list(meta["detectors"]),
            skills=skills,
            missing=list(meta["missing"]),
            event_log=list(meta["event_log"]),
            trials=int(meta["trials"]),
            wall_s=float(meta["wall_s"]),
            condition_images={
                k[len(prefix[0]) :]: v for k, v in arrays.items() if k.startswith(prefix[0])
            },
            exploration_tips={
                k[len(prefix[1]) :]: v for k, v in arrays.items() if k.startswith(prefix[1])
            },
            provenance=dict(_table(meta.get("provenance", {}), "provenance")),
            affordance_threshold=float(meta["affordance_threshold"]),
            diverged_trials=int(meta.get("diverged_trials", 0)),
            trials_by_part=dict(meta.get("trials_by_part", {})),
        )


def _table(value, what: str) -> dict:
    """A JSON object of a stored library, or TypeError (a corrupt file, not a bug)."""
    if not isinstance(value, dict):
        raise TypeError(f"{what}: not a table")
    return value
