#!/usr/bin/env bash
# Sets everything up (scripts/setup.sh) and runs the default test suite: every test except the
# labels long (sweeps, swarm32 with processes), sanitize (two sanitizer rebuilds) and fuzz.
#   scripts/test.sh           the fast loop (about 15 minutes after the build on 2 cores)
#   scripts/test.sh --full    then the sanitizer and fuzz suites too, as .ci/run does
# Any other arguments go to ctest (e.g. -R SwarmRuntime). Long suites: ctest --test-dir build -L long
set -euo pipefail
cd "$(dirname "$0")/.."
full=0
if [[ "${1:-}" == "--full" ]]; then
  full=1
  shift
fi
scripts/setup.sh
cleanup() { fastdds shm clean >/dev/null 2>&1 || true; }
trap cleanup EXIT
ctest --test-dir build --output-on-failure --timeout 900 -LE 'long|sanitize|fuzz' "$@"
if ((full)); then
  ctest --test-dir build --output-on-failure --timeout 1800 -L 'sanitize|fuzz' -LE long
fi
