"""What the commands show: summaries (the JSON they write), the tables they print (rich) and
the figures people would rather look at than tables (matplotlib, Agg; PNG and SVG)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Circle, Rectangle  # noqa: E402
from rich.table import Table  # noqa: E402

from tooluse_cli.bodies.modelgen import TOY_RADIUS  # noqa: E402
from tooluse_cli.bodies.state import toy_start  # noqa: E402
from tooluse_cli.config import Config  # noqa: E402

SKILL_ORDER = ("P", "R", "T", "N", "E", "W", "S")


def save_figure(fig, path: Path) -> list[Path]:
    """A figure as PNG and SVG beside each other (`path` without its suffix), then closed."""
    out = []
    for ext in (".png", ".svg"):
        p = path.with_suffix(ext)
        fig.savefig(p, dpi=130, bbox_inches="tight")
        out.append(p)
    plt.close(fig)
    return out


def exploration_figure(cfg: Config, tips: dict[str, np.ndarray], path: Path) -> list[Path]:
    """Paper Fig. 5: tool-tip paths of exploratory actions from each initial condition, seen
    from above (East right, North up)."""
    names = list(cfg.conditions)
    fig, axes = plt.subplots(1, len(names), figsize=(3.2 * len(names), 3.4), sharey=True)
    cx, cy = cfg.scene.area_centre
    half = cfg.scene.area_size / 2
    for ax, name in zip(np.atleast_1d(axes), names):
        for path_xyz in tips.get(name, []):
            ax.plot(-path_xyz[:, 1], path_xyz[:, 0], lw=0.7, alpha=0.6)
            ax.plot(-path_xyz[0, 1], path_xyz[0, 0], "k.", ms=4)
        tx, ty = toy_start(cfg, name)
        ax.add_patch(Circle((-ty, tx), TOY_RADIUS, color="red"))
        ax.add_patch(
            Rectangle((-cy - half, cx - half), 2 * half, 2 * half, color="blue", alpha=0.5)
        )
        ax.set_title(f"{name} ({len(tips.get(name, []))} actions)", fontsize=9)
        ax.set_xlabel("East (m)")
        ax.set_aspect("equal")
        ax.set_xlim(-0.15, 0.65)
        ax.set_ylim(0.15, 0.75)
    np.atleast_1d(axes)[0].set_ylabel("North (m)")
    fig.suptitle("Exploration: tool-tip trajectories from the four initial conditions")
    return save_figure(fig, path)


def abstraction_rgb(image: np.ndarray) -> np.ndarray:
    """(2, rows, cols) abstraction -> an RGB picture (toy red, tip green)."""
    rgb = np.zeros((*image.shape[1:], 3))
    rgb[..., 0], rgb[..., 1] = image[0], image[1]
    return np.clip(rgb * 1.5, 0, 1)


def affordance_figure(library, path: Path) -> list[Path]:
    """Paper Fig. 6 (thin links): which skills each condition's image affords, with the
    affordance probability on the link, each label placed along its link where it clears the
    labels already placed; beside it, every condition x skill affordance as a heat map."""
    conditions = list(library.condition_images)
    skills = [s for s in SKILL_ORDER if s in library.skills] + [
        s for s in library.skills if s not in SKILL_ORDER
    ]
    value = {
        (c, s): float(library.skills[s].affordance.predict(library.condition_images[c].ravel())[0])
        if library.skills[s].affordance
        else 0.0
        for c in conditions
        for s in skills
    }
    fig = plt.figure(figsize=(11, 1.6 * len(conditions)))
    ax = fig.add_axes([0.18, 0.02, 0.45, 0.9])
    ax.set_xlim(0, 1)
    ax.set_ylim(-0.5, max(len(conditions), len(skills)) - 0.5)
    ax.axis("off")
    ys_c = np.linspace(len(skills) - 1, 0, len(conditions)) if len(conditions) > 1 else [0]
    ys_s = np.arange(len(skills))[::-1]
    placed: list[tuple[float, float]] = []
    for c, yc in zip(conditions, ys_c):
        img_ax = fig.add_axes([0.01, 0.02 + 0.9 * (yc + 0.5) / len(skills) - 0.09, 0.16, 0.18])
        img_ax.imshow(abstraction_rgb(library.condition_images[c]), interpolation="nearest")
        img_ax.set_title(c, fontsize=8)
        img_ax.axis("off")
        for s, ys in zip(skills, ys_s):
            if not library.skills[s].afforded.get(c):
                continue
            ax.plot([0.02, 0.8], [yc, ys], color="0.3", lw=0.8)
            x, y = _label_spot(placed, (0.02, yc), (0.8, ys))
            placed.append((x, y))
            ax.text(
                x,
                y,
                f"{value[(c, s)]:.2f}",
                fontsize=6,
                color="0.2",
                ha="center",
                va="center",
                bbox={"facecolor": "white", "edgecolor": "none", "pad": 0.5},
            )
    ax.scatter([0.82] * len(skills), ys_s, s=160, color="tab:orange", zorder=3)
    for s, ys in zip(skills, ys_s):
        ax.text(0.87, ys, s, va="center", fontsize=11)
    heat = fig.add_axes([0.72, 0.12, 0.26, 0.7])
    grid = np.array([[value[(c, s)] for s in skills] for c in conditions])
    heat.imshow(grid, cmap="Greys", vmin=0, vmax=1, aspect="auto")
    heat.set_xticks(range(len(skills)), skills)
    heat.set_yticks(range(len(conditions)), conditions, fontsize=8)
    for i, c in enumerate(conditions):
        for j, s in enumerate(skills):
            heat.text(
                j,
                i,
                f"{grid[i, j]:.2f}",
                ha="center",
                va="center",
                fontsize=7,
                color="white" if grid[i, j] > 0.5 else "black",
                fontweight="bold" if library.skills[s].afforded.get(c) else "normal",
            )
    heat.set_title("affordance (bold: afforded)", fontsize=9)
    fig.suptitle("Affordances learned in free play (links: afforded)", fontsize=10)
    return save_figure(fig, path)


def _label_spot(
    placed, a, b, fractions=(0.7, 0.55, 0.85, 0.4, 0.25, 0.62, 0.47, 0.78), clear=(0.09, 0.3)
):
    """A point along the link a -> b whose label box clears every label already placed (in
    axis units: x and y apart by at least `clear`); the first fraction that does, else the
    one farthest from the others."""
    points = [(a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])) for f in fractions]

    def gap(p):
        return min(
            (max(abs(p[0] - q[0]) / clear[0], abs(p[1] - q[1]) / clear[1]) for q in placed),
            default=np.inf,
        )

    for p in points:
        if gap(p) >= 1.0:
            return p
    return max(points, key=gap)


def focuses(library, name: str) -> int:
    """How many times exploration focused on an event skill with a competence check (0 for R
    and P, when no check was run, `learning.competence.refocus_limit` = 0, and for an event seen
    fewer than `learning.focus.starts` times, learned after exploration)."""
    return sum(name in e.get("competence", {}) for e in library.event_log)


TRIAL_KINDS = {
    "explore": "exploration",
    "search": "event skills' search",
    "discover": "their discovery",
    "check": "their checks of the mean",
    "final": "their final candidates",
    "competence": "their competence checks",
    "R": "R",
    "P": "P",
    "affordances": "affordance runs",
}


def trials_by_kind(library) -> dict[str, int]:
    """Where an infant's trials went, summed over skills by kind (TRIAL_KINDS: exploration, the
    event skills' search (starts and updates), their discovery, the checks of their mean, their
    final candidates' repeats and competence checks, all of R's and P's, the affordance runs);
    {} for a library that did not record it."""
    out = dict.fromkeys(TRIAL_KINDS.values(), 0)
    for part, n in library.trials_by_part.items():
        skill, _, kind = part.partition("/")
        out[TRIAL_KINDS[skill if skill in ("R", "P") or not kind else kind]] += n
    return {k: v for k, v in out.items() if v}


def explore_summary(library) -> dict:
    """The explore command's summary.json content."""
    return {
        "seed": library.seed,
        "detectors": library.detectors,
        "skills": {
            name: {
                "origin": s.origin,
                "discovered_at_trial": s.discovered_at_trial,
                "focuses": focuses(library, name),
                "competence": s.competence,
                "success": s.success,
                "afforded": s.afforded,
                # R: the skills it has a primitive after (practised from their ends)
                **({"after": sorted(s.gate.after)} if s.gate is not None else {}),
            }
            for name, s in library.skills.items()
        },
        "missing": library.missing,
        "trials": library.trials,
        "diverged_trials": library.diverged_trials,
        "trials_by_part": library.trials_by_part,
        "wall_s": library.wall_s,
        "events": len(library.event_log),
        # every learned array, hashed: equal only for bit-identical libraries
        "fingerprint": library.fingerprint(),
        "provenance": library.provenance,  # how the library was made (free play's config)
    }


# ------------------------------------------------------------------- tables --
def number(x) -> str:
    """A rate or statistic for a table: two decimals, "-" when undefined."""
    return "-" if x is None else f"{x:.2f}"


def explore_tables(
    library, summary: dict, conditions: list[str], reused: str, reliability_runs: int
) -> list:
    """What `explore` prints: the skills (discovery, competence, success per condition,
    afforded) and the notes under them."""
    void = f", {library.diverged_trials} void (physics diverged)" if library.diverged_trials else ""
    table = Table(
        title=f"Infant {library.seed}: skills ({library.trials} trials{void}, "
        f"{library.wall_s:.0f} s"
        f"{', from the ' + ('shipped set' if reused == 'shipped' else 'store') if reused else ''})"
    )
    for col in ("skill", "discovered at", "competence (focuses)", *conditions):
        table.add_column(col)
    measured = summary.get("reliability", {}).get("success", {})
    for name, s in library.skills.items():
        fresh = measured.get(name)
        cells = [
            f"{s.success[c]:.2f}{f' ({fresh[c]:.2f})' if fresh else ''}"
            f"{' *' if s.afforded[c] else ''}"
            for c in conditions
        ]
        competence = (
            "-"
            if s.competence is None
            else f"{s.competence:.2f} ({summary['skills'][name]['focuses']})"
        )
        table.add_row(
            name,
            "-" if s.discovered_at_trial is None else str(s.discovered_at_trial),
            competence,
            *cells,
        )
    out = [
        table,
        "competence: the kept skill's best rate on its check after a focus; success under motor "
        "noise per condition"
        f"{f' (in parentheses: on {reliability_runs} fresh runs)' if reliability_runs else ''}"
        "; * = afforded there",
    ]
    after = summary["skills"].get("R", {}).get("after")
    if after is not None:
        out.append(
            "R after a skill (practised from its ends with the toy at the tool tip): "
            + (", ".join(after) or "none (R's base runs after every skill)")
        )
    spent = trials_by_kind(library)
    if spent:
        out.append("trials: " + ", ".join(f"{k} {v}" for k, v in spent.items()))
    if library.missing:
        out.append(f"[yellow]not found within the budget: {', '.join(library.missing)}")
    return out


def lab_summary(
    library,
    strategy: str,
    sequences: int,
    tests: int,
    skills: list[str],
    results: dict,
    conditions: dict,
    provenance: dict,
) -> dict:
    """The test-lab command's summary.json content: {close|far: result} of `run_infant_lab`."""
    return {
        "seed": library.seed,
        "strategy": strategy,
        "sequences": sequences,
        "tests": tests,
        "skills": skills,
        "success": {label: r["success"] for label, r in results.items()},
        "mean_actions_to_success": {
            label: r["mean_actions_to_success"] for label, r in results.items()
        },
        "traces": {label: r["traces"] for label, r in results.items()},
        "conditions": conditions,
        "provenance": provenance,
    }


def lab_tables(summary: dict) -> list:
    """What `test-lab` prints: success per condition, then each condition's first test sequence
    step by step (afforded, selection probabilities, chosen, reward: the paper's Tables II-V)."""
    table = Table(
        title=f"Lab: infant {summary['seed']}, {summary['strategy']}, {summary['sequences']} "
        f"sequences, skills {','.join(summary['skills'])}"
    )
    for col in ("condition", "success", "mean actions to success"):
        table.add_column(col)
    for label, rate in summary["success"].items():
        m = summary["mean_actions_to_success"][label]
        table.add_row(
            f"{label} ({summary['conditions'][label]})",
            f"{rate:.2f}",
            "-" if m is None else f"{m:.1f}",
        )
    out = [table]
    for label, traces in summary["traces"].items():
        trace = Table(title=f"Example test sequence, {label}")
        for col in ("step", "afforded", "selection probabilities", "chosen", "reward"):
            trace.add_column(col)
        for k, step in enumerate(traces[0], 1):
            probs = " ".join(f"{a}:{p:.2f}" for a, p in step["probabilities"].items())
            trace.add_row(
                str(k), ",".join(step["afforded"]), probs, step["chosen"], f"{step['reward']:g}"
            )
        out.append(trace)
    return out


def longitudinal_table(summary: dict, out_dir: Path) -> list:
    """What `longitudinal` prints: each infant's far curve and its suddenness."""
    ages = summary["ages"]
    table = Table(title=f"Longitudinal {summary['design']}: far success per infant ({out_dir})")
    for col in ("infant", *map(str, ages), "suddenness"):
        table.add_column(col)
    for seed, curve in summary["curves"].items():
        table.add_row(
            seed,
            *(f"{curve[str(a)]['far']:.1f}" for a in ages),
            number(summary["suddenness"][seed]),
        )
    s = summary["suddenness_summary"]
    return [
        table,
        f"suddenness: mean {number(s['mean'])}, 95% CI [{number(s['ci_low'])}, "
        f"{number(s['ci_high'])}], "
        f"{s['infants_rising']} of {s['infants']} infants rising",
    ]


def compare_tables(summary: dict, out_dir: Path) -> list:
    """What `compare` prints: the cross-section's far curves with suddenness and r, then the
    verdict on each claim."""
    table = Table(title=f"Cross-section, far success (mean) by age ({out_dir})")
    ages = summary["ages"]
    for col in ("design", *map(str, ages), "suddenness [CI]", "r"):
        table.add_column(col)
    for d, g in summary["cross_section"].items():
        s = summary["suddenness"][d]
        table.add_row(
            d,
            *(number(g[str(a)]["far"]["mean"]) for a in ages),
            f"{number(s['mean'])} [{number(s['ci_low'])}, {number(s['ci_high'])}]",
            number(summary["pearson_r"][d]),
        )
    out = [table]
    for name, c in summary["claims_detail"].items():
        out.append(f"{VERDICT_MARK[c['verdict']]}[/]: {name}: {c['because']}")
    out.append(f"report: {out_dir / 'report.md'}")
    return out


VERDICT_MARK = {
    "holds": "[green]holds",
    "fails": "[red]does not hold",
    "cannot judge": "[yellow]cannot judge",
}


def sweep_table(summary: dict, out_dir: Path) -> list:
    """What `sweep` prints: one row a point, each claim ✔/✗, then which claims flip."""
    table = Table(
        title=f"Sweep: {summary['measure']}, infants per point: {summary['infants']} "
        f"({out_dir / 'sweep.md'})"
    )
    claims = sorted({c for r in summary["points"] for c in r["claims"]})
    for col in ("point", *claims):
        table.add_column(col, overflow="fold")
    for r in summary["points"]:
        table.add_row(r["label"], *("[green]✔" if r["claims"].get(c) else "[red]✗" for c in claims))
    return [table] + [
        f"flips: {c} (does not hold at {'; '.join(where)})" for c, where in summary["flips"].items()
    ]
