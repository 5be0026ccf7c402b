#!/usr/bin/env bash
# Runs one libFuzzer harness for a bounded time, seeded with the committed regression inputs
# (and, for the scenario loader, the project's scenario files). A finding leaves its input in
# OUT_DIR/artifacts/ and fails the test.
# Usage: run_fuzzer.sh SOURCE_DIR FUZZ_BUILD_DIR NAME SECONDS   (NAME: message, scenario or maps)
set -u -o pipefail
src="$1"
build="$2"
name="$3"
seconds="$4"
binary="$build/fuzz_$name"
[[ -x "$binary" ]] || {
  echo "SKIP: $binary not built" >&2
  exit 77
}
work="$build/run_$name"
rm -rf "$work"
mkdir -p "$work/corpus" "$work/artifacts"
seeds=("$src/tests/fuzz/corpus/$name")
extra=()
if [[ "$name" == scenario ]]; then
  seeds+=("$src/configs/scenarios")
  extra+=(-dict="$src/tests/fuzz/scenario.dict")
fi
"$binary" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
  -artifact_prefix="$work/artifacts/" "${extra[@]}" "$work/corpus" "${seeds[@]}" \
  > "$work/fuzz.log" 2>&1
rc=$?
grep -E '^(stat::number_of_executed_units|stat::new_units_added|#[0-9]+ +DONE)' "$work/fuzz.log"
if [[ $rc -ne 0 ]]; then
  tail -60 "$work/fuzz.log"
  echo "FAIL: fuzz_$name found a problem; inputs in $work/artifacts/" >&2
  exit 1
fi
echo "PASS: fuzz_$name ran ${seconds}s without a finding"
