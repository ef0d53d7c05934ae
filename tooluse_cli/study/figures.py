"""The study's figures (paper Figs. 7/10, 8a, 8b, 9, 11a-c, 12) and its Markdown report, from a
`compare` or `longitudinal` summary (plain data, so they can be redrawn from summary.json)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from tooluse_cli.report import number, plt, save_figure

COLOURS = {"close": "tab:blue", "far": "tab:red"}


def _ages(summary) -> list[int]:
    return [int(a) for a in summary["ages"]]


def group_figure(cross: dict, ages, title: str, path: Path, designs=None) -> list[Path]:
    """Success (mean +- s.e.) against age, close and far, for one or more designs."""
    designs = designs or list(cross)
    many = len(designs) > 2  # the legend beside the axes, not over the lines
    fig, ax = plt.subplots(figsize=(6.8, 3.4) if many else (4.6, 3.4))
    styles = ["-o", "--s", ":^", "-.D", "-x", "--v"]
    for k, design in enumerate(designs):
        for cond in ("close", "far"):
            m = [cross[design][str(a)][cond]["mean"] for a in ages]
            se = [cross[design][str(a)][cond]["se"] or 0.0 for a in ages]
            m = [np.nan if v is None else v for v in m]
            ax.errorbar(
                ages,
                m,
                yerr=se,
                fmt=styles[k % len(styles)],
                color=COLOURS[cond],
                capsize=3,
                label=f"{design}, {cond}" if len(designs) > 1 else cond,
            )
    ax.set(
        xlabel="age (months)", ylabel="success rate", ylim=(-0.05, 1.05), xticks=ages, title=title
    )
    if many:
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0))
        fig.tight_layout()
    else:
        ax.legend(fontsize=7, loc="best")
    return save_figure(fig, path)


def individual_figure(curves: dict, ages, title: str, path: Path) -> list[Path]:
    """Each infant's far success against age (paper Fig. 11)."""
    fig, ax = plt.subplots(figsize=(4.6, 3.4))
    for seed, by_age in curves.items():
        ax.plot(
            ages,
            [by_age[str(a)]["far"] for a in ages],
            "-o",
            ms=3,
            lw=1,
            alpha=0.8,
            label=f"infant {seed}",
        )
    ax.set(
        xlabel="age (months)",
        ylabel="far success rate",
        ylim=(-0.05, 1.05),
        xticks=ages,
        title=title,
    )
    if len(curves) <= 10:
        ax.legend(fontsize=6, ncol=2, loc="upper left")
    return save_figure(fig, path)


def suddenness_figure(summary: dict, path: Path) -> list[Path]:
    """Suddenness of individual curves per design: infants (dots), mean and bootstrap CI (paper "
    "Fig. 12)."""
    fig, ax = plt.subplots(figsize=(4.6, 3.2))
    designs = list(summary["suddenness"])
    for k, d in enumerate(designs):
        vals = [v for v in summary["suddenness_by_infant"][d].values() if v is not None]
        ax.plot(
            np.full(len(vals), k) + np.linspace(-0.12, 0.12, max(len(vals), 1))[: len(vals)],
            vals,
            "o",
            color="0.6",
            ms=4,
        )
        s = summary["suddenness"][d]
        if s["mean"] is not None:
            ax.errorbar(
                [k],
                [s["mean"]],
                yerr=[[s["mean"] - s["ci_low"]], [s["ci_high"] - s["mean"]]],
                fmt="D",
                color="k",
                capsize=5,
            )
    ax.set_xticks(range(len(designs)), designs, fontsize=8)
    ax.set(
        ylabel="suddenness (largest step / total rise)",
        ylim=(0, 1.05),
        title="Suddenness of individual far curves",
    )
    return save_figure(fig, path)


def infant_figure(summary: dict, path: Path) -> list[Path]:
    """Paper Figs. 7 and 10: the infant data when digitised numbers were given; otherwise the
    reference statements, drawn as what they constrain (no invented numbers)."""
    fig, ax = plt.subplots(figsize=(5.2, 3.4))
    points = summary.get("infant_data")
    if points:
        for design, mark in (("cross-section", "-o"), ("longitudinal", ":.")):
            for cond in ("close", "far"):
                rows = [p for p in points if p["design"] == design and p["condition"] == cond]
                if design == "cross-section" and rows:
                    rows.sort(key=lambda p: p["age_months"])
                    ax.errorbar(
                        [p["age_months"] for p in rows],
                        [p["success"] for p in rows],
                        yerr=[p["se"] or 0.0 for p in rows],
                        fmt=mark,
                        color=COLOURS[cond],
                        capsize=3,
                        label=f"{design}, {cond}",
                    )
                elif rows:
                    for inf in sorted({p["infant"] for p in rows}):
                        r = sorted(
                            (p for p in rows if p["infant"] == inf), key=lambda p: p["age_months"]
                        )
                        ax.plot(
                            [p["age_months"] for p in r],
                            [p["success"] for p in r],
                            mark,
                            color=COLOURS[cond],
                            alpha=0.5,
                        )
        ax.set(ylabel="success rate", ylim=(-0.05, 1.05))
        ax.legend(fontsize=7)
        title = "Infant data (user-supplied)"
    else:
        ax.axis("off")
        lines = [
            f"- {s['design']}, {s['condition']}, {s['ages']}: {s['text']}"
            for s in summary["infant_reference"]["statement"]
        ]
        ax.text(
            0,
            1,
            "Infant reference: statements only (no per-age numbers available)\n\n"
            + "\n".join(_wrap(line) for line in lines),
            va="top",
            fontsize=7,
            family="monospace",
        )
        title = "Infant data (Rat-Fischer et al. 2012; Fagard et al. 2014)"
    ax.set_title(title, fontsize=9)
    return save_figure(fig, path)


def _wrap(text: str, width: int = 78) -> str:
    import textwrap

    return "\n  ".join(textwrap.wrap(text, width))


def compare_figures(summary: dict, out: Path) -> list[Path]:
    ages = _ages(summary)
    cross, files = summary["cross_section"], []
    files += infant_figure(summary, out / "fig7_10_infant_data")
    titles = {
        "h1-planning": ("fig8a_h1_cross_section", "H1: planning grows with age"),
        "h2-planning": ("fig8b_h2_cross_section", "H2: IM events grow with age"),
    }
    for d, (name, title) in titles.items():
        if d in cross:
            files += group_figure(cross, ages, title, out / name, [d])
    if "h2-planning" in cross and "h2-trial-and-error" in cross:
        files += group_figure(
            cross,
            ages,
            "H2: planning vs trial and error",
            out / "fig9_h2_planning_vs_te",
            ["h2-planning", "h2-trial-and-error"],
        )
    if set(cross) - {"h1-planning", "h2-planning", "h2-trial-and-error"}:  # a plugin's design
        files += group_figure(cross, ages, "Every design", out / "fig8_designs", list(cross))
    for letter, d in zip("abcdefgh", summary["longitudinal"]):
        files += individual_figure(
            summary["longitudinal"][d],
            ages,
            f"Longitudinal, {d}",
            out / f"fig11{letter}_{d.replace('-', '_')}",
        )
    files += suddenness_figure(summary, out / "fig12_suddenness")
    return files


def longitudinal_figure(summary: dict, out: Path) -> list[Path]:
    return individual_figure(
        summary["curves"],
        _ages(summary),
        f"Longitudinal, {summary['design']}",
        out / f"fig11_{summary['design'].replace('-', '_')}",
    )


def report_markdown(summary: dict) -> str:
    """The compare report: tables, Pearson r, suddenness with CIs, verdicts."""
    ages = _ages(summary)
    prov = summary["provenance"]
    out = [
        "# tooluse compare: hypotheses against the infant data",
        "",
        f"Infants per age: {summary['infants_per_age']} ({summary['cross_section_seeds']} seeds "
        "across "
        f"ages), first seed {summary['first_seed']}. tooluse {prov['versions'].get('tooluse')}, "
        f"drake {prov['versions'].get('drake')}; the resolved config is in summary.json.",
        "",
        "## Claims",
        "",
        "| claim | verdict | because |",
        "|---|---|---|",
    ]
    for name, c in summary["claims_detail"].items():
        out.append(f"| {name} | {c['verdict']} | {c['because']} |")
    out += ["", "## Cross-section (mean ± s.e. success)", ""]
    for d, g in summary["cross_section"].items():
        out += [f"### {d}", "", "| age | close | far |", "|---|---|---|"]
        for a in ages:
            cells = [
                f"{number(g[str(a)][c]['mean'])} ± {number(g[str(a)][c]['se'])}"
                for c in ("close", "far")
            ]
            out.append(f"| {a} | {cells[0]} | {cells[1]} |")
        out.append("")
    out += [
        "## Longitudinal: suddenness of individual far curves",
        "",
        "Largest single age-step gain over the total rise (1 = a step); curves rising less than "
        "the study's `min_rise` are undefined and left out. 95% percentile bootstrap CI of the "
        "mean.",
        "",
        "| design | mean | CI | infants rising / all |",
        "|---|---|---|---|",
    ]
    for d, s in summary["suddenness"].items():
        ci = "-" if s["ci_low"] is None else f"[{s['ci_low']:.2f}, {s['ci_high']:.2f}]"
        out.append(f"| {d} | {number(s['mean'])} | {ci} | {s['infants_rising']} / {s['infants']} |")
    out += ["", "## Pearson r against the infant far curve", ""]
    if summary["pearson_r_note"]:
        out.append(summary["pearson_r_note"] + ".")
    out += ["", "| design | r |", "|---|---|"] + [
        f"| {d} | {number(r)} |" for d, r in summary["pearson_r"].items()
    ]
    out += ["", "## Infant reference", ""]
    ref = summary["infant_reference"]
    out += [f"- {v}" for v in ref["provenance"].values()]
    out += [
        f"- {s['design']}, {s['condition']}, ages {s['ages']}: {s['text']}"
        for s in ref["statement"]
    ]
    return "\n".join(out) + "\n"
