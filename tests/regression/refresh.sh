#!/usr/bin/env bash
# Rewrites the "value" of every statistic in tests/regression/*/expected.json (or only the cases
# named) from this build's drawings, keeping the tolerances. Review the diff before committing:
# a value that moves by more than its tolerance is a change in behaviour, not noise.
#   tests/regression/refresh.sh [BUILD_DIR] [CASE...]     (BUILD_DIR defaults to build)
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
shift || true
filter='Cases/Regression.*'
if [ $# -gt 0 ]; then
  filter=
  for c in "$@"; do filter+="${filter:+:}Cases/Regression.StatisticsWithinTolerance/${c//[^A-Za-z0-9]/_}"; done
fi
INKMAT_REGRESSION_UPDATE=1 "$build/inkmat_tests" --gtest_filter="$filter"
git --no-pager diff --stat -- tests/regression || true
