#!/usr/bin/env bash
# ParaviewView.WritesAScriptThatOpensTheFramesAsRenderShowsThem beside a pvbatch that is on PATH
# but cannot import paraview.simple (Debian 12's paraview without python3-paraview, played by a
# script that runs /usr/bin/python3 without its site packages): the test must be skipped with the
# probe's reason (tests/probe.h), not fail. Exit 77 (ctest: skipped) when /usr/bin/python3, which
# plays the broken pvbatch, does not run.
#
#   tests/sim/broken_pvbatch_test.sh SIM_TESTS
set -uo pipefail
sim_tests=${1:?path of the sim_tests executable}
test_name=ParaviewView.WritesAScriptThatOpensTheFramesAsRenderShowsThem
if ! timeout -k 10 60 /usr/bin/python3 -S -c 'import sys' >/dev/null 2>&1; then
  echo "broken_pvbatch_test: skipped: /usr/bin/python3 -S does not run here (Debian: python3); it plays the broken pvbatch"
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat >"$work/pvbatch" <<'FAKE'
#!/bin/sh
# A pvbatch whose Python has no paraview module: the script fails at `import paraview.simple`.
exec /usr/bin/python3 -S "$@"
FAKE
chmod +x "$work/pvbatch"
status=0
env -u PERIGRAN_PVBATCH PATH="$work:$PATH" "$sim_tests" --gtest_filter="$test_name" >"$work/out" 2>&1 ||
  status=$?
cat "$work/out"
failed=0
expect() { # WHAT PATTERN: the output holds PATTERN (a fixed string)
  if ! grep -qF -- "$2" "$work/out"; then
    echo "broken_pvbatch_test: FAIL: $1: no \"$2\" in the output above" >&2
    failed=1
  fi
}
if ((status != 0)); then
  echo "broken_pvbatch_test: FAIL: $test_name exited with status $status" >&2
  failed=1
fi
expect "the test is skipped" "[  SKIPPED ] $test_name"
expect "the reason names the probe" "pvbatch does not work here: \`"
expect "the reason says why" "ModuleNotFoundError: No module named 'paraview'"
if ((failed)); then exit 1; fi
echo "broken_pvbatch_test: $test_name was skipped with the probe's reason"
