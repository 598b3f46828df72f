#!/usr/bin/env bash
# Re-resolve constraints.txt, the exact versions both Quick start commands and .ci/run
# install (pip install -c constraints.txt ...). Run it after changing a dependency in
# pyproject.toml or to take new releases, then run the README's test command and commit
# the file only if that passes. Needs uv (`pip install uv`) and PyPI.
set -euo pipefail
cd "$(dirname "$0")/.."
uv=${UV:-uv}
{
  cat <<'HEAD'
# The exact versions the tests, ruff, mypy and the benchmarks were last checked with.
# Both Quick start commands and .ci/run install with `pip install -c constraints.txt`, so
# a new release of a dependency cannot change what a fresh machine gets. Every extra
# (dev, local, sim3d, bench) is pinned, for any platform, Python 3.11 and newer.
# Made by scripts/lock.sh; do not edit by hand (CONTRIBUTING.md, "Dependencies").
HEAD
  "$uv" pip compile pyproject.toml --extra dev --extra local --extra sim3d --extra bench --universal \
    --python-version 3.11 --no-header --annotation-style line --quiet
} > constraints.txt.new
mv constraints.txt.new constraints.txt
echo "wrote constraints.txt ($(grep -c '==' constraints.txt) pins)"
