#!/usr/bin/env bash
# Report tests, one step per ctest test: run | html | mcap | bad_input.
# Usage: report_test.sh STEP BIN_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
step=$1 bin=$2 src=$3 work=$4
here="$src/tests/report"
rec="$work/run/recording.jsonl"

need_node_modules() {
  [[ -d "$here/node_modules/@mcap/core" && -d "$here/node_modules/playwright-core" ]] ||
    { echo "tests/report/node_modules missing: run scripts/setup.sh"; exit 1; }
}
need_recording() {
  [[ -s "$rec" ]] || { echo "no recording at $rec (the report_swarm_run test makes it)"; exit 1; }
}

case "$step" in
  run)
    rm -rf "$work/run"
    mkdir -p "$work"
    status=0
    timeout -k 5 100 "$bin/swarm_launch" "$src/configs/scenarios/corridor5.yaml" --out "$work/run" \
      --domain 69 --plain --log-level warn || status=$?
    fastdds shm clean >/dev/null 2>&1 || true
    need_recording
    echo "swarm_launch exit $status, $(wc -l <"$rec") recording lines"
    ;;
  html)
    need_node_modules
    need_recording
    tmp=$(mktemp -d)
    trap 'rm -rf "$tmp"' EXIT
    "$bin/swarm_report" "$rec" --out "$tmp/out"
    grep -q '<script id="report-data"' "$tmp/out/report.html"
    if grep -Eq '<script[^>]+src=|<link[^>]+href=' "$tmp/out/report.html"; then
      echo "report.html references external files"; exit 1
    fi
    timeout -k 5 100 node "$here/check_report_page.mjs" "$tmp/out/report.html" "$tmp/screenshot.png"
    [[ -s "$tmp/screenshot.png" ]]
    ;;
  mcap)
    need_node_modules
    need_recording
    tmp=$(mktemp -d)
    trap 'rm -rf "$tmp"' EXIT
    "$bin/swarm_report" "$rec" --mcap "$tmp/run.mcap"
    timeout -k 5 60 node "$here/check_mcap.mjs" "$tmp/run.mcap" "$rec"
    ;;
  bad_input)
    tmp=$(mktemp -d)
    trap 'rm -rf "$tmp"' EXIT
    expect_bad() {  # file, expected text in stderr
      local status=0
      "$bin/swarm_report" "$1" --out "$tmp/out" 2>"$tmp/err" || status=$?
      [[ $status -eq 3 ]] || { echo "exit $status for $1, expected 3"; cat "$tmp/err"; exit 1; }
      grep -qF -- "$2" "$tmp/err" || { echo "stderr lacks '$2':"; cat "$tmp/err"; exit 1; }
    }
    expect_bad "$tmp/missing.jsonl" "$tmp/missing.jsonl: cannot open"
    echo '{"type":"header","format":"other"}' >"$tmp/header.jsonl"
    expect_bad "$tmp/header.jsonl" "header.jsonl:1:"
    : >"$tmp/empty.jsonl"
    expect_bad "$tmp/empty.jsonl" "empty.jsonl:1:"
    printf '%s\n' '{"type":"header","format":"swarm-recording","version":1,"start_time_s":0,"time_scale":1,"required_separation_m":1,"bounds":{"min":[0,0,0],"max":[1,1,1]},"vehicles":[{"id":1,"start":[0,0,0],"goal":[1,1,1]}],"obstacles":[]}' \
      '{"type":"state","recv_time_s":0,"vehicle":1,"time_s":0,"position":[0,0,0]}' '{"type":"state",' >"$tmp/broken.jsonl"
    expect_bad "$tmp/broken.jsonl" "broken.jsonl:3:"
    printf '%s\n' "$(head -1 "$tmp/broken.jsonl")" \
      '{"type":"trajectory","recv_time_s":0,"vehicle":1,"revision":0,"start_time_s":0,"time_scale":1,"degree":3,"control_points":[[0,0,0]],"knots":[0,1]}' >"$tmp/spline.jsonl"
    expect_bad "$tmp/spline.jsonl" "spline.jsonl:2: trajectory is not a valid B-spline"
    head -2 "$tmp/broken.jsonl" >"$tmp/ok.jsonl"
    "$bin/swarm_report" "$tmp/ok.jsonl" --out "$tmp/out" --mcap "$tmp/ok.mcap" >/dev/null
    [[ -s "$tmp/out/report.html" && -s "$tmp/ok.mcap" ]]
    ;;
  *) echo "unknown step $step"; exit 2 ;;
esac
