# A GitHub Actions workflow for a lab that builds on tooluse: copy it to .github/workflows/.
# It installs the tool, reruns a small study (examples/ci/ci.toml) with the run store cached
# between runs, and fails when its numbers differ from the reference committed beside it.
# The reference travels: made under tooluse's portable kernels (the default), it verifies bit for
# bit on any x86-64 CPU with FMA3, whichever CPU made it (docs/model.md, Reproducibility). Make
# a new one with `examples/ci/reproduce.sh --update` when the model changes, and commit it. What
# does not travel: results made with TOOLUSE_KERNELS=host, or on a CPU without FMA3 (verify
# then says so; compare --check, the claims, is the check that remains).
name: tooluse reproducibility
on: [push, pull_request]
jobs:
  reproduce:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - uses: actions/cache@v4
        with:
          path: tooluse-runs
          key: tooluse-runs-${{ hashFiles('pyproject.toml', 'tooluse_cli/**', 'plugins/**', 'examples/ci/ci.toml') }}
      - run: python -m venv .venv && .venv/bin/pip install -e .
      - name: the numbers are the reference's
        run: TOOLUSE=.venv/bin/tooluse examples/ci/reproduce.sh ci-result
      - name: the paper's claims hold
        # Exit 1 while a claim does not hold (a small study holds few; with --profile quick or
        # paper this is the check that matters: docs/results.md says which hold today).
        continue-on-error: true
        run: TOOLUSE=.venv/bin/tooluse examples/ci/reproduce.sh --check ci-result
      - uses: actions/upload-artifact@v4
        with:
          name: ci-result
          path: ci-result
