#!/usr/bin/env bash
# Runs a whole swarm with every vehicle, the monitor and (optionally) a discovery server in
# its own network namespace. The namespaces hang off one bridge that lives in a namespace of
# its own, on a private /24 that exists only inside them, so the host's interfaces, routes
# and firewall are never touched. Every process uses the UDP-only transport, so shared memory
# cannot bypass the network. Checks the monitor's report.json and always cleans up.
#
# Usage: netns_swarm.sh --bin DIR --config FILE --out DIR [--mode MODE] [--domain D]
#                       [--loss PERCENT] [--timeout S] [--block-multicast]
#                       [--partition IDS:AT:FOR]
#   MODE: multicast (default), initial_peers or discovery_server; the last two block
#         multicast (239.255.0.0/16) with nftables in every namespace (--block-multicast
#         does so in multicast mode too: the negative control, which must fail).
#   --loss P: nftables in every vehicle namespace drops P % of the UDP packets it receives
#             from the swarm subnet (numgen random); the monitor's namespace is lossless.
#   --partition IDS:AT:FOR: AT s after the vehicles start, the vehicles IDS (comma list) and the
#             others stop hearing each other (nftables drops UDP between the two groups in both
#             directions) for FOR s, then the partition heals; the monitor hears everyone.
# Exit: 0 pass, 1 fail, 2 usage, 77 skipped (not root, no `ip netns`, or no nft when needed).
set -u -o pipefail

bin_dir=""
config=""
out_dir=""
mode="multicast"
domain=60
loss=0
timeout_s=100
block_multicast=0
partition=""

usage() {
  sed -n '2,15p' "$0" >&2
  exit 2
}

while [[ $# -gt 0 ]]; do
  case "$1" in
    --bin) bin_dir="$2"; shift 2 ;;
    --config) config="$2"; shift 2 ;;
    --out) out_dir="$2"; shift 2 ;;
    --mode) mode="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --loss) loss="$2"; shift 2 ;;
    --timeout) timeout_s="$2"; shift 2 ;;
    --block-multicast) block_multicast=1; shift ;;
    --partition) partition="$2"; shift 2 ;;
    *) usage ;;
  esac
done
[[ -n "$bin_dir" && -n "$config" && -n "$out_dir" ]] || usage
case "$mode" in multicast | initial_peers | discovery_server) ;; *) usage ;; esac
[[ "$mode" == multicast ]] || block_multicast=1

skip() {
  echo "SKIP: $*" >&2
  exit 77
}

[[ $(id -u) -eq 0 ]] || skip "needs root for network namespaces"
command -v ip > /dev/null || skip "iproute2 (ip) not installed"
probe="swtprobe$$"
ip netns add "$probe" 2> /dev/null || skip "ip netns unavailable"
ip netns del "$probe"
if [[ -n "$partition" && ! "$partition" =~ ^[0-9]+(,[0-9]+)*:[0-9.]+:[0-9.]+$ ]]; then
  usage
fi
if [[ "$block_multicast" == 1 || "$loss" != 0 || -n "$partition" ]]; then
  command -v nft > /dev/null || skip "nftables (nft) not installed"
fi
command -v jq > /dev/null || skip "jq not installed"

agent="$bin_dir/swarm_agent"
monitor="$bin_dir/swarm_monitor"
[[ -x "$agent" && -x "$monitor" ]] || {
  echo "FAIL: $agent or $monitor missing" >&2
  exit 1
}

mapfile -t ids < <(grep -oE '^[[:space:]]*-[[:space:]]*\{[[:space:]]*id:[[:space:]]*[0-9]+' "$config" |
  grep -oE '[0-9]+$')
[[ ${#ids[@]} -gt 0 ]] || {
  echo "FAIL: no vehicle ids found in $config" >&2
  exit 1
}

prefix="swt$$"
subnet="10.231.$((domain % 250)).0"
net3="${subnet%.0}"
bridge_ns="${prefix}br"
monitor_ns="${prefix}m"
server_ns="${prefix}ds"
monitor_ip="$net3.2"
server_ip="$net3.3"
server_port=11811
namespaces=()
pids=()

mkdir -p "$out_dir"
rm -f "$out_dir"/report.json "$out_dir"/*.log

# shellcheck disable=SC2317 # invoked by the EXIT trap
cleanup() {
  local pid ns
  for pid in "${pids[@]}"; do
    kill -TERM "$pid" 2> /dev/null
  done
  sleep 0.5
  for pid in "${pids[@]}"; do
    kill -KILL "$pid" 2> /dev/null
  done
  for ns in "${namespaces[@]}"; do
    for pid in $(ip netns pids "$ns" 2> /dev/null); do
      kill -KILL "$pid" 2> /dev/null
    done
  done
  for pid in "${pids[@]}"; do
    wait "$pid" 2> /dev/null
  done
  for ns in "${namespaces[@]}"; do
    ip netns del "$ns" 2> /dev/null
  done
  fastdds shm clean > /dev/null 2>&1
}
trap cleanup EXIT
trap 'exit 1' INT TERM

# Creates namespace $1 with address $2 on a veth into the bridge; $3 is the bridge port name.
add_host() {
  local ns="$1" addr="$2" port="$3"
  ip netns add "$ns" || return 1
  namespaces+=("$ns")
  ip -n "$bridge_ns" link add "$port" type veth peer name eth0 netns "$ns" || return 1
  ip -n "$bridge_ns" link set "$port" master br0 up || return 1
  ip -n "$ns" link set lo up || return 1
  ip -n "$ns" addr add "$addr/24" dev eth0 || return 1
  ip -n "$ns" link set eth0 up || return 1
  ip -n "$ns" route add 224.0.0.0/4 dev eth0 || return 1
}

# Installs the nftables rules of namespace $1; $2 = 1 adds the loss rule.
add_rules() {
  local ns="$1" lossy="$2" rules=""
  if [[ "$block_multicast" == 1 ]]; then
    rules+="table inet swt_mcast {
  chain out { type filter hook output priority 0; ip daddr 239.255.0.0/16 counter drop; }
  chain in { type filter hook input priority 0; ip daddr 239.255.0.0/16 counter drop; }
}
"
  fi
  if [[ "$lossy" == 1 && "$loss" != 0 ]]; then
    rules+="table inet swt_loss {
  chain in { type filter hook input priority 0; ip saddr $subnet/24 meta l4proto udp numgen random mod 100 < $loss counter drop; }
}
"
  fi
  [[ -z "$rules" ]] || ip netns exec "$ns" nft -f - <<< "$rules"
}

setup_network() {
  ip netns add "$bridge_ns" || return 1
  namespaces+=("$bridge_ns")
  ip -n "$bridge_ns" link add br0 type bridge mcast_snooping 0 || return 1
  ip -n "$bridge_ns" link set br0 up || return 1
  ip -n "$bridge_ns" link set lo up || return 1
  add_host "$monitor_ns" "$monitor_ip" pm || return 1
  add_rules "$monitor_ns" 0 || return 1
  if [[ "$mode" == discovery_server ]]; then
    add_host "$server_ns" "$server_ip" pds || return 1
    add_rules "$server_ns" 0 || return 1
  fi
  local id
  for id in "${ids[@]}"; do
    add_host "${prefix}v$id" "$net3.$((10 + id))" "pv$id" || return 1
    add_rules "${prefix}v$id" 1 || return 1
  done
}

# Network flags for a participant whose own address is $1.
net_flags() {
  local self="$1" addr id
  local flags=(--transport udp --domain "$domain" --discovery "$mode")
  case "$mode" in
    initial_peers)
      for addr in "$monitor_ip" $(for id in "${ids[@]}"; do echo "$net3.$((10 + id))"; done); do
        [[ "$addr" == "$self" ]] || flags+=(--peer "$addr")
      done
      ;;
    discovery_server) flags+=(--discovery-server "$server_ip:$server_port") ;;
  esac
  echo "${flags[@]}"
}

if ! setup_network; then
  echo "FAIL: could not set up the namespaces" >&2
  exit 1
fi

if [[ "$mode" == discovery_server ]]; then
  ip netns exec "$server_ns" fastdds discovery -i 0 -l "$server_ip" -p "$server_port" \
    > "$out_dir/server.log" 2>&1 &
  pids+=($!)
  for _ in $(seq 50); do
    ip netns exec "$server_ns" ss -lun 2> /dev/null | grep -q ":$server_port " && break
    sleep 0.1
  done
fi

start_s=$(date +%s.%N)
# shellcheck disable=SC2046
ip netns exec "$monitor_ns" "$monitor" --config "$config" --out "$out_dir" \
  --timeout "$timeout_s" $(net_flags "$monitor_ip") > "$out_dir/monitor.log" 2>&1 &
monitor_pid=$!
pids+=("$monitor_pid")
agent_pids=()
for id in "${ids[@]}"; do
  # shellcheck disable=SC2046
  ip netns exec "${prefix}v$id" "$agent" --config "$config" --id "$id" \
    $(net_flags "$net3.$((10 + id))") > "$out_dir/agent$id.log" 2>&1 &
  pids+=($!)
  agent_pids+=($!)
done

# Sums the packets dropped by nftables table $1 over all namespaces.
dropped() {
  local ns total=0 n
  for ns in "${namespaces[@]}"; do
    for n in $(ip netns exec "$ns" nft list table inet "$1" 2> /dev/null |
      grep -oE 'packets [0-9]+' | grep -oE '[0-9]+'); do
      total=$((total + n))
    done
  done
  echo "$total"
}

# Cuts the swarm in two for a while, then heals it (the rules live in the vehicles' own
# namespaces and go with them; the healing deletes them explicitly).
partition_cut() {
  local group="${partition%%:*}" rest="${partition#*:}"
  local at="${rest%%:*}" length="${rest#*:}" id other ns side
  sleep "$at"
  for id in "${ids[@]}"; do
    side=0
    [[ ",$group," == *",$id,"* ]] && side=1
    ns="${prefix}v$id"
    local drops=""
    for other in "${ids[@]}"; do
      local other_side=0
      [[ ",$group," == *",$other,"* ]] && other_side=1
            [[ $side != "$other_side" ]] &&
        drops+="    ip saddr $net3.$((10 + other)) meta l4proto udp counter drop
"
    done
    ip netns exec "$ns" nft -f - << EOF_RULES
table inet swt_part {
  chain in {
    type filter hook input priority 0;
$drops  }
}
EOF_RULES
  done
  echo "partition: $group cut off at +${at}s for ${length}s" >&2
  sleep "$length"
  # The proof that the cut was real: packets the rules dropped, then the healing.
  echo "partition_dropped=$(dropped swt_part)"
  for id in "${ids[@]}"; do ip netns exec "${prefix}v$id" nft delete table inet swt_part; done
  echo "partition healed" >&2
}
if [[ -n "$partition" ]]; then
  partition_cut > "$out_dir/partition.log" 2>&1 &
  pids+=($!)
fi

# The monitor gives up on its own after --timeout; this bound only guards against a hang.
deadline=$(($(date +%s) + ${timeout_s%.*} + 30))
while kill -0 "$monitor_pid" 2> /dev/null && [[ $(date +%s) -lt $deadline ]]; do
  sleep 0.5
done
if kill -0 "$monitor_pid" 2> /dev/null; then
  echo "FAIL: monitor still running after the deadline" >&2
  exit 1
fi
wait "$monitor_pid"
monitor_rc=$?
wall_s=$(awk -v a="$start_s" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')

agent_fail=0
for i in "${!agent_pids[@]}"; do
  for _ in $(seq 100); do
    kill -0 "${agent_pids[$i]}" 2> /dev/null || break
    sleep 0.1
  done
  if kill -0 "${agent_pids[$i]}" 2> /dev/null; then
    echo "agent ${ids[$i]}: still running after the monitor finished" >&2
    agent_fail=1
  else
    wait "${agent_pids[$i]}"
    rc=$?
    [[ $rc -eq 0 ]] || {
      echo "agent ${ids[$i]}: exit code $rc" >&2
      agent_fail=1
    }
  fi
done

report="$out_dir/report.json"
if [[ ! -s "$report" ]]; then
  echo "FAIL: no report (monitor exit $monitor_rc); logs in $out_dir" >&2
  exit 1
fi
summary=$(jq -c '{vehicles, arrived, collisions, separation_violations, min_separation_m,
  roadmap_digests_equal, agreement_time_s, rejected_messages, undecodable_messages}' "$report")
echo "netns mode=$mode block_multicast=$block_multicast loss=$loss% domain=$domain wall_s=$wall_s" \
  "multicast_dropped=$(dropped swt_mcast) loss_dropped=$(dropped swt_loss)" \
  "partition=${partition:-none} report=$summary"
partition_ok=1
if [[ -n "$partition" ]]; then
  part_dropped=$(grep -oE 'partition_dropped=[0-9]+' "$out_dir/partition.log" | grep -oE '[0-9]+$')
  echo "partition dropped ${part_dropped:-0} packets"
  [[ "${part_dropped:-0}" -gt 0 ]] || partition_ok=0
fi
if jq -e '.vehicles > 0 and .arrived == .vehicles and .collisions == 0 and
  .separation_violations == 0 and .roadmap_digests_equal == true' "$report" > /dev/null &&
  [[ $monitor_rc -eq 0 && $agent_fail -eq 0 && $partition_ok -eq 1 ]]; then
  echo "PASS"
  exit 0
fi
echo "FAIL: monitor exit $monitor_rc, agent failure $agent_fail; logs in $out_dir" >&2
exit 1
