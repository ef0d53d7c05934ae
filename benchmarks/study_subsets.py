"""What a smaller study of the same infants would show: every claim of `tooluse compare`, judged
by the study's own analysis (study/analysis.py) on every group of k of a finished study's
infants, for each k. A measurement for choosing how far a short study can shrink its infants
(each infant's lab results are its own, so a k-infant study of these seeds is exactly such a
group). Needs a study whose cross-section is its longitudinal group (`study.cross_section_seeds
= "shared"`, the paper and quick profiles). No trials: it reads the study's summary.json.

    python benchmarks/study_subsets.py benchmarks/results/compare_paper/summary.json
        [--sizes 2,3,4,5] [--out FILE]

Per size: the groups of that many infants, and the share of them in which each claim holds,
fails or cannot be judged; the share in which far rises with age by `claims.far_rise_min`
under each hypothesis.
"""

from __future__ import annotations

import tooluse_cli  # noqa: F401  (first: it pins the portable kernels before numpy loads)

# isort: split
import argparse
import itertools
import json
from pathlib import Path

from common import RESULTS
from tooluse_cli.config import Config
from tooluse_cli.study import analysis


def judged(cfg: Config, summary: dict, seeds: list[str]) -> tuple[dict, dict]:
    """The claims' verdicts and each hypothesis's far rise (oldest minus youngest age) for the
    infants `seeds` of a study's summary, as `compare` would report them for those alone."""
    ages = list(cfg.study.ages)
    curves = {
        design: {int(s): {int(a): v for a, v in by_seed[s].items()} for s in seeds if s in by_seed}
        for design, by_seed in summary["longitudinal"].items()
    }
    cross = {design: analysis.group_means(c, ages) for design, c in curves.items()}
    _, sudden = analysis.suddenness_by_design(cfg, curves, int(summary["first_seed"]))
    rise = {d: g[ages[-1]]["far"]["mean"] - g[ages[0]]["far"]["mean"] for d, g in cross.items()}
    verdicts = analysis.claims(cfg, cross, sudden)
    return {k: v["verdict"] for k, v in verdicts.items()}, rise


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("summary", type=Path, help="a `tooluse compare` summary.json")
    ap.add_argument("--sizes", default="2,3,4,5")
    ap.add_argument("--out", type=Path, default=None)
    args = ap.parse_args()
    try:
        summary = json.loads(args.summary.read_text())
        cfg = Config.model_validate(summary["provenance"]["config"])
    except (OSError, ValueError, KeyError) as exc:
        raise SystemExit(f"error: {args.summary}: not a compare summary ({exc})") from None
    if cfg.study.cross_section_seeds != "shared":
        raise SystemExit("error: the study's cross-section is not its longitudinal group")
    seeds = sorted(next(iter(summary["longitudinal"].values())), key=int)
    whole, _ = judged(cfg, summary, seeds)
    stated = {c: v["verdict"] for c, v in summary["claims_detail"].items()}
    if whole != stated:  # the analysis must be the study's own: all infants, its verdicts
        raise SystemExit(f"error: all infants judged {whole}, the study said {stated}")
    sizes = [int(k) for k in args.sizes.split(",")] + [len(seeds)]
    out = {}
    for k in sorted(set(sizes)):
        groups = list(itertools.combinations(seeds, k))
        tally: dict[str, dict[str, int]] = {}
        rises: dict[str, int] = {}
        for group in groups:
            verdicts, rise = judged(cfg, summary, list(group))
            for claim, v in verdicts.items():
                tally.setdefault(claim, {"holds": 0, "fails": 0, "cannot judge": 0})[v] += 1
            for design, r in rise.items():
                rises[design] = rises.get(design, 0) + (r >= cfg.claims.far_rise_min - 1e-9)
        n = len(groups)
        out[k] = {
            "groups": n,
            "claims": {c: {v: round(m / n, 3) for v, m in t.items()} for c, t in tally.items()},
            "far_rises": {d: round(m / n, 3) for d, m in rises.items()},
        }
        print(
            f"{k} infants ({n} groups): far rises by {cfg.claims.far_rise_min} in",
            ", ".join(f"{d} {s:.0%}" for d, s in out[k]["far_rises"].items()),
            "| claims holding:",
            ", ".join(f"{c} {t['holds']:.0%}" for c, t in out[k]["claims"].items()),
            flush=True,
        )
    result = {
        "benchmark": "study_subsets",
        "study": str(args.summary),
        "first_seed": summary["first_seed"],
        "seeds": seeds,
        "by_size": out,
        "study_provenance": {k: v for k, v in summary["provenance"].items() if k != "config"},
    }
    # Beside the study's own results: results/seeds10-19/compare_paper -> results/seeds10-19/.
    group, results = args.summary.resolve().parent.parent, RESULTS.resolve()
    folder = group if results in [group, *group.parents] else RESULTS
    path = args.out or folder / f"study_subsets_{args.summary.parent.name}.json"
    path.write_text(json.dumps(result, indent=1) + "\n")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
