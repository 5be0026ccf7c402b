#!/usr/bin/env bash
# Replays every committed input under CORPUS/NAME once through fuzz_NAME (no mutation): the
# regression test for findings that were fixed. CORPUS defaults to tests/fuzz/corpus; findings
# not yet fixed wait in tests/fuzz/pending (move them to corpus once fixed).
# Usage: run_regression.sh SOURCE_DIR FUZZ_BUILD_DIR [CORPUS]
set -u -o pipefail
src="$1"
build="$2"
corpus="${3:-$src/tests/fuzz/corpus}"
status=0
for name in message scenario maps; do
  binary="$build/fuzz_$name"
  [[ -d "$corpus/$name" ]] || continue
  [[ -x "$binary" ]] || {
    echo "SKIP: $binary not built" >&2
    exit 77
  }
  mapfile -t inputs < <(find "$corpus/$name" -type f ! -name '.*' | sort)
  [[ ${#inputs[@]} -gt 0 ]] || continue
  if "$binary" -rss_limit_mb=2048 -timeout=10 "${inputs[@]}" > "$build/regression_$name.log" 2>&1; then
    echo "PASS: ${#inputs[@]} $name inputs"
  else
    tail -40 "$build/regression_$name.log"
    echo "FAIL: a $name regression input fails (log: $build/regression_$name.log)" >&2
    status=1
  fi
done
exit $status
