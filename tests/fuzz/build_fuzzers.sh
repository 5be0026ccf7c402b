#!/usr/bin/env bash
# Builds the libFuzzer harnesses with clang (-fsanitize=fuzzer,address,undefined) against the
# swarm_common sources, in a directory of their own, apart from the project's gcc build.
# Usage: build_fuzzers.sh SOURCE_DIR OUT_DIR. Exit 77 (skip) if clang++ or libFuzzer is missing.
set -eu -o pipefail
src="$1"
out="$2"
cxx="${SWARM_FUZZ_CXX:-$(command -v clang++-14 || command -v clang++ || true)}"
if [[ -z "$cxx" ]]; then
  echo "SKIP: clang++ not installed (Debian: clang-14, libclang-rt-14-dev)" >&2
  exit 77
fi
if ! echo 'extern "C" int LLVMFuzzerTestOneInput(const char*, unsigned long) { return 0; }' |
  "$cxx" -x c++ -fsanitize=fuzzer - -o /dev/null 2> /dev/null; then
  echo "SKIP: $cxx cannot link libFuzzer (Debian: libclang-rt-14-dev)" >&2
  exit 77
fi
mkdir -p "$out/obj"
# shellcheck disable=SC2054 # the commas separate sanitizers inside one flag
flags=(-std=c++17 -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined
  -fno-sanitize-recover=undefined -I"$src/common/include" -I"$src/common/src/env" -isystem /usr/include/eigen3)

# Rebuilds OBJ from CPP when the object is older than the source or any project header.
compile() {
  local cpp="$1" obj="$2" extra="$3"
  if [[ -f "$obj" && "$obj" -nt "$cpp" && -z $(find "$src/common/include" -newer "$obj" -print -quit) ]]; then
    return 0
  fi
  "$cxx" "${flags[@]}" "$extra" -c "$cpp" -o "$obj"
}

objs=()
pids=()
# swarm_common's sources: every module of common/src but plan (swarm_plan, which needs the grid).
for cpp in "$src"/common/src/{config,conflict,core,env,maps,msg,roadmap,spline}/*.cpp; do
  obj="$out/obj/$(basename "${cpp%.cpp}").o"
  objs+=("$obj")
  compile "$cpp" "$obj" "-fsanitize=fuzzer-no-link" &
  pids+=($!)
  if [[ ${#pids[@]} -ge 2 ]]; then
    wait "${pids[0]}"
    pids=("${pids[@]:1}")
  fi
done
for pid in "${pids[@]}"; do wait "$pid"; done

for name in fuzz_message fuzz_scenario fuzz_maps; do
  compile "$src/tests/fuzz/$name.cpp" "$out/obj/$name.main.o" "-fsanitize=fuzzer"
  "$cxx" "${flags[@]}" -fsanitize=fuzzer "$out/obj/$name.main.o" "${objs[@]}" -lyaml-cpp -loctomap -loctomath -lpthread \
    -o "$out/$name"
done
echo "built $out/fuzz_message $out/fuzz_scenario $out/fuzz_maps with $cxx"
