#!/bin/bash
# Discovery of N bare dds_probe participants started at once, each publishing one trajectory and
# waiting for the N-1 others' (docs/benchmarks.md, "Transports"). Prints the median and last
# time to finish, the CPU of all of them, and their exit codes (3: a peer never heard in 90 s).
# usage: bench/scale/discovery_probe.sh N DOMAIN [dds_probe options, e.g. --poll-ms 20 --transport builtin]
set -u
n=$1
domain=$2
shift 2
probe="$(cd "$(dirname "$0")/../.." && pwd)/build/bin/dds_probe"
dir=$(mktemp -d /tmp/discovery_probe.XXXXXX)
fastdds shm clean > /dev/null 2>&1
start=$(date +%s.%N)
pids=()
for i in $(seq 1 "$n"); do
  (
    /usr/bin/time -f "%U %S" -o "$dir/cpu_$i" "$probe" --domain "$domain" --name "p$i" \
      --publish "$i:1" --exit-after-trajectories $((n - 1)) --linger 1 --timeout 90 "$@" \
      > "$dir/out_$i" 2>&1
    rc=$?
    echo "$(date +%s.%N) $rc" > "$dir/done_$i"
  ) &
  pids+=($!)
done
wait "${pids[@]}"
cat "$dir"/done_* | awk -v s="$start" '{print $1 - s - 1}' | sort -n |
  awk -v n="$n" '{a[NR] = $1} END {printf "N %d median %.1f s last %.1f s", n, a[int((NR + 1) / 2)], a[NR]}'
grep -hv Command "$dir"/cpu_* | awk '{c += $1 + $2} END {printf ", CPU %.1f s, exit codes:", c}'
cat "$dir"/done_* | awk '{print $2}' | sort | uniq -c | awk '{printf " %s x%s", $2, $1}'
echo
rm -rf "$dir"
