#!/usr/bin/env bash
# What the CI job (examples/ci/tooluse-ci.yml) runs; tests/test_ci_example.py runs it too.
#   examples/ci/reproduce.sh [OUT]            the study, then verify it against reference/
#   examples/ci/reproduce.sh --update [OUT]   the study, then make it the reference
#   examples/ci/reproduce.sh --check [OUT]    the study, failing unless every claim holds
# Environment: TOOLUSE (the command, default tooluse), STORE (default tooluse-runs: cache it
# between runs), TOLERANCE (default 0: bit for bit; under the portable kernels, the default, the
# same seed gives the same numbers on any x86-64 CPU with FMA3: docs/model.md, Reproducibility).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
mode=verify
case "${1:-}" in --update|--check) mode="${1#--}"; shift ;; esac
out="${1:-ci-result}"
tooluse="${TOOLUSE:-tooluse}"
if [ "$mode" = check ]; then
  exec $tooluse compare --config "$here/ci.toml" --store "${STORE:-tooluse-runs}" --out "$out" --check
fi
$tooluse compare --config "$here/ci.toml" --store "${STORE:-tooluse-runs}" --out "$out"
if [ "$mode" = update ]; then
  mkdir -p "$here/reference" && cp "$out/summary.json" "$here/reference/summary.json"
  echo "reference updated: $here/reference/summary.json"
else
  $tooluse verify "$out" --against "$here/reference" --tolerance "${TOLERANCE:-0}"
fi
