#!/usr/bin/env bash
# Configures and builds a sanitizer build of this source tree in a directory of its own, runs a
# chosen set of its ctest tests and fails on any failed test or any sanitizer report, including
# reports from child processes (agents, monitors, probes): every sanitizer writes its reports to
# files under SUB_DIR/sanitizer-logs (log_path), and any such file fails the run.
#
# Usage: run_sanitized.sh asan|asan_long|tsan SOURCE_DIR SUB_DIR CXX_COMPILER
#   asan: -DSWARM_SANITIZE=address,undefined; the unit tests (labels core, grid), the dds tests
#         and the real-process corridor5 swarm run, except the 32-vehicle negotiation and the
#         every-pair handshake sweeps.
#   asan_long: the same build; only those (about 6 min under ASan).
#   tsan: -DSWARM_SANITIZE=thread; the multi-threaded parts: the roadmap's parallel edge checks,
#         the DDS transport and its listener-thread mailbox (in one process and across dds_probe
#         processes) and the in-process multi-vehicle negotiation.
# SWARM_SANITIZE_JOBS (default 2) sets the build parallelism.
set -eu -o pipefail
mode="$1"
src="$2"
sub="$3"
cxx="$4"
here="$(cd "$(dirname "$0")" && pwd)"
jobs="${SWARM_SANITIZE_JOBS:-2}"
logs="$sub/sanitizer-logs"

# targets: the aggregate target of tests/sanitize/CMakeLists.txt that builds what the tests
# need; selections: ctest selections (arguments after `ctest --test-dir SUB_DIR`), run in turn.
case "$mode" in
  asan)
    sanitize="address,undefined"
    targets=swarm_sanitize_asan_targets
    selections=("-L ^(core|grid|dds)$ -LE ^long$ -E ^(format_check|.*(ThirtyTwoVehicles|ForEveryPair).*)$"
      "-R ^SwarmRuntime\.Corridor5AllArriveSafelyWithRescaledKnots$")
    ;;
  asan_long)
    sanitize="address,undefined"
    targets=swarm_sanitize_asan_targets
    selections=("-R (ThirtyTwoVehicles|ForEveryPair)")
    ;;
  tsan)
    sanitize="thread"
    targets=swarm_sanitize_tsan_targets
    # The 32-vehicle negotiation (about 9 min under TSan) and the every-pair handshake sweeps run
    # in the ASan build only.
    selections=("-R ^(Roadmap\.|SwarmNegotiation\.|DdsTransport\.|DdsMultiProcess\.) -E (ThirtyTwoVehicles|ForEveryPair)")
    ;;
  *)
    echo "usage: $0 asan|asan_long|tsan SOURCE_DIR SUB_DIR CXX_COMPILER" >&2
    exit 2
    ;;
esac

# Shared-memory segments of killed DDS processes are removed whatever happens.
cleanup() { fastdds shm clean > /dev/null 2>&1 || true; }
trap cleanup EXIT

start=$(date +%s)
nice cmake -S "$src" -B "$sub" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_COMPILER="$cxx" -DSWARM_SANITIZE="$sanitize" > "$sub.configure.log" 2>&1 ||
  {
    cat "$sub.configure.log"
    exit 1
  }
# Test discovery runs the binaries during the build: their reports go to the same log files.
rm -rf "$logs"
mkdir -p "$logs"
# halt_on_error/abort_on_error: the first report ends the process with an error exit.
# new_delete_type_mismatch=0: Debian's libfastrtps 2.9 deletes its RTPSWriter with a sized delete
# of the wrong size (RTPSWriter::~RTPSWriter, every DataWriter's deletion: 88 or 64 bytes
# allocated, 56 freed; seen in every DDS test). It is inside the uninstrumented library, so the
# check is off; every other ASan check stays on for our code and the library alike.
export ASAN_OPTIONS="log_path=$logs/asan:detect_leaks=1:detect_stack_use_after_return=1:strict_string_checks=1:check_initialization_order=1:halt_on_error=1:new_delete_type_mismatch=0"
export LSAN_OPTIONS="suppressions=$here/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="log_path=$logs/ubsan:print_stacktrace=1:halt_on_error=1"
export TSAN_OPTIONS="log_path=$logs/tsan:suppressions=$here/tsan.supp:print_suppressions=0:second_deadlock_stack=1"
nice cmake --build "$sub" -j"$jobs" --target "$targets"
built=$(date +%s)

status=0
for selection in "${selections[@]}"; do
  # shellcheck disable=SC2086 # each selection is a list of ctest arguments
  ctest --test-dir "$sub" --output-on-failure --no-tests=error --timeout 600 $selection ||
    status=1
done
done_at=$(date +%s)

reports=$(find "$logs" -type f | sort)
if [[ -n "$reports" ]]; then
  for f in $reports; do
    echo "=== sanitizer report $f"
    cat "$f"
  done
  echo "FAIL: $(echo "$reports" | wc -l) sanitizer report file(s) under $logs" >&2
  status=1
fi
echo "$mode: configure+build $((built - start)) s, tests $((done_at - built)) s"
exit "$status"
