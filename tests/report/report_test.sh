#!/usr/bin/env bash
# Report tests, one step per ctest test: run | html | mcap | bad_input | reference_run |
# reference_html.
# Usage: report_test.sh STEP BIN_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
step=$1 bin=$2 src=$3 work=$4
here="$src/tests/report"
rec="$work/run/recording.jsonl"
rec41="$work/run41/recording.jsonl"

need_node_modules() {
  [[ -d "$here/node_modules/@mcap/core" && -d "$here/node_modules/playwright-core" &&
     -d "$here/node_modules/@foxglove/schemas" && -d "$here/node_modules/ajv" ]] ||
    { echo "tests/report/node_modules missing: run scripts/setup.sh"; exit 1; }
}
need_recording() {
  [[ -s "$rec" ]] || { echo "no recording at $rec (the report_swarm_run test makes it)"; exit 1; }
}
# launch_run SCENARIO RUN_DIR DOMAIN: a real local swarm run that leaves RUN_DIR/recording.jsonl.
launch_run() {
  rm -rf "$work/$2"
  mkdir -p "$work"
  local status=0
  timeout -k 5 100 "$bin/swarm_launch" "$src/configs/scenarios/$1.yaml" --out "$work/$2" \
    --domain "$3" --plain --log-level warn || status=$?
  fastdds shm clean >/dev/null 2>&1 || true
  [[ -s "$work/$2/recording.jsonl" ]] || { echo "no recording at $work/$2/recording.jsonl"; exit 1; }
  echo "swarm_launch exit $status, $(wc -l <"$work/$2/recording.jsonl") recording lines"
}

case "$step" in
  run) launch_run corridor5 run 69 ;;
  reference_run) launch_run thesis_table41 run41 67 ;;
  reference_html)
    need_node_modules
    [[ -s "$rec41" ]] || { echo "no recording at $rec41 (the report_reference_run test makes it)"; exit 1; }
    tmp=$(mktemp -d)
    trap 'rm -rf "$tmp"' EXIT
    # The recording names its scenario file (absolute here), whose reference_knots give the table.
    "$bin/swarm_report" "$rec41" --out "$tmp/out"
    grep -q '"reference_knots":{' "$tmp/out/report.html"
    timeout -k 5 100 node "$here/check_report_page.mjs" "$tmp/out/report.html" "$tmp/screenshot.png" \
      --expect-reference 5
    # --scenario overrides it: a scenario without reference_knots gives no table.
    "$bin/swarm_report" "$rec41" --out "$tmp/other" --scenario "$src/configs/scenarios/corridor5.yaml"
    grep -q '"reference_knots":null' "$tmp/other/report.html"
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
    # The same flight with a 40,000-point point-cloud obstacle: drawn downsampled.
    node "$here/make_obstacle_recording.mjs" "$rec" "$tmp/obstacles.jsonl"
    "$bin/swarm_report" "$tmp/obstacles.jsonl" --out "$tmp/obstacles"
    timeout -k 5 100 node "$here/check_report_page.mjs" "$tmp/obstacles/report.html" "$tmp/obstacles.png" --expect-cloud
    ;;
  mcap)
    need_node_modules
    need_recording
    tmp=$(mktemp -d)
    trap 'rm -rf "$tmp"' EXIT
    "$bin/swarm_report" "$rec" --mcap "$tmp/run.mcap"
    timeout -k 5 60 node "$here/check_mcap.mjs" "$tmp/run.mcap" "$rec"
    # The same flight with a point cloud, scripted and observed obstacles and an event added.
    node "$here/make_obstacle_recording.mjs" "$rec" "$tmp/obstacles.jsonl"
    "$bin/swarm_report" "$tmp/obstacles.jsonl" --mcap "$tmp/obstacles.mcap"
    timeout -k 5 60 node "$here/check_mcap.mjs" "$tmp/obstacles.mcap" "$tmp/obstacles.jsonl"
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
    head -1 "$tmp/broken.jsonl" | sed 's/"obstacles":\[\]/"obstacles":[{"torus":{}}]/' >"$tmp/shape.jsonl"
    expect_bad "$tmp/shape.jsonl" "shape.jsonl:1: an obstacle shape is none of box, sphere, cylinder, point_cloud"
    printf '%s\n' "$(head -1 "$tmp/broken.jsonl")" \
      '{"type":"obstacle","recv_time_s":0,"id":5,"kind":"dynamic","shape":7,"position":[0,0,0],"size":[1,0,0]}' >"$tmp/obstacle.jsonl"
    expect_bad "$tmp/obstacle.jsonl" "obstacle.jsonl:2: obstacle shape must be 0, 1 or 2"
    head -2 "$tmp/broken.jsonl" >"$tmp/ok.jsonl"
    "$bin/swarm_report" "$tmp/ok.jsonl" --out "$tmp/out" --mcap "$tmp/ok.mcap" >/dev/null
    [[ -s "$tmp/out/report.html" && -s "$tmp/ok.mcap" ]]
    # An explicit --scenario that does not load is bad input, named.
    status=0
    "$bin/swarm_report" "$tmp/ok.jsonl" --out "$tmp/out" --scenario "$tmp/missing.yaml" \
      2>"$tmp/err" || status=$?
    [[ $status -eq 3 ]] && grep -qF "missing.yaml" "$tmp/err" ||
      { echo "bad --scenario: exit $status"; cat "$tmp/err"; exit 1; }
    ;;
  *) echo "unknown step $step"; exit 2 ;;
esac
