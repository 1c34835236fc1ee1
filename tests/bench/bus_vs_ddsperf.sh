#!/usr/bin/env bash
# Bus layer vs Cyclone's own ddsperf, same machine, same loopback config, same
# run: round-trip latency (ping/pong, keep-last 1, waitset) and throughput
# (pub as fast as possible, sub with a waitset) for 1 KB, 100 KB and 1 MB.
# A third column runs the same sample type and QoS as the layer through the
# bare Cyclone C API (farsight-bench-bus --bare): the difference between it
# and the layer is what the layer itself costs; the difference between it and
# ddsperf is the message type and QoS. Prints a table and key=value lines;
# ratios are farsight / baseline (latency: lower is better, < 1.2 means under
# 20 % added; throughput: higher is better, > 0.8 likewise). Runs at raised
# priority when allowed, so a busy machine disturbs it less.
#
# usage: tests/bench/bus_vs_ddsperf.sh [BIN_DIR] [SECONDS]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
bin="${1:-$root/build/default/bin}"
secs="${2:-3}"
export CYCLONEDDS_URI="file://$root/deploy/dds/loopback.xml"
command -v ddsperf >/dev/null || { echo "ddsperf not found: install cyclonedds-tools (make deps)" >&2; exit 1; }
bench="$bin/farsight-bench-bus"
[ -x "$bench" ] || { echo "$bench not built (make build)" >&2; exit 1; }

domain=$(( 60 + RANDOM % 30 ))
prio=""
if nice -n -10 true 2>/dev/null; then prio="nice -n -10"; fi
tmp="$(mktemp -d)"
cleanup() { pkill -P $$ 2>/dev/null || true; rm -rf "$tmp"; }
trap cleanup EXIT

median() { sort -g | awk '{a[NR]=$1} END {if (NR==0) {print "nan"} else if (NR%2) {print a[(NR+1)/2]} else {print (a[NR/2]+a[NR/2+1])/2}}'; }

ddsperf_rtt() {  # size -> median of the per-second median round trips [us]
  $prio ddsperf -i "$domain" -D $((secs + 2)) pong waitset >/dev/null 2>&1 &
  local pong=$!
  $prio ddsperf -i "$domain" -D $((secs + 1)) ping size "$1" waitset >"$tmp/ping.txt" 2>&1 || true
  kill "$pong" 2>/dev/null || true; wait "$pong" 2>/dev/null || true
  # lines: "... size N mean Xus min Yus 50% Zus 90% ..."; skip the first second (discovery, warm-up)
  grep -o ' 50% [0-9.]*us' "$tmp/ping.txt" | tail -n +2 | sed 's/ 50% //; s/us//' | median
}

farsight_rtt() {  # size [--bare]
  $prio "$bench" pong -d "$domain" ${2:-} &
  local pong=$!
  $prio "$bench" ping -d "$domain" -s "$1" -D "$secs" ${2:-} >"$tmp/fping.txt"
  kill -TERM "$pong"; wait "$pong" 2>/dev/null || true
  sed -n 's/.*rtt_p50_us=\([0-9.]*\).*/\1/p' "$tmp/fping.txt"
}

ddsperf_rate() {  # size -> median per-second receive rate [MB/s]
  $prio ddsperf -i "$domain" -D $((secs + 2)) sub waitset >"$tmp/sub.txt" 2>&1 &
  local sub=$!
  $prio ddsperf -i "$domain" -D $((secs + 1)) pub size "$1" >/dev/null 2>&1 || true
  wait "$sub" 2>/dev/null || true
  # lines: "... size N total T lost L delta D lost L rate R kS/s M Mb/s (...)"; skip first and last second
  grep -o 'rate [0-9.]* kS/s [0-9.]* Mb/s' "$tmp/sub.txt" | awk '{print $4/8}' | sed '1d;$d' | median
}

farsight_rate() {  # size [--bare]
  $prio "$bench" sub -d "$domain" -D "$secs" ${2:-} >"$tmp/fsub.txt" &
  local sub=$!
  $prio "$bench" pub -d "$domain" -s "$1" -D $((secs + 1)) ${2:-} || true
  wait "$sub"
  sed -n 's/.*rate_mbps=\([0-9.]*\).*/\1/p' "$tmp/fsub.txt" | awk '{print $1/8}'
}

ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (b > 0) printf "%.2f", a / b; else print "nan" }'; }

printf '%-6s | %12s %12s %12s %6s %6s | %12s %12s %12s %6s %6s\n' size "ddsperf rtt" "bare rtt" "farsight rtt" "/dds" "/bare" "ddsperf MB/s" "bare MB/s" "farsight MB/s" "/dds" "/bare"
for label in 1KB:1024 100KB:102400 1MB:1048576; do
  name="${label%%:*}"; size="${label##*:}"
  d_rtt=$(ddsperf_rtt "$size"); b_rtt=$(farsight_rtt "$size" --bare); f_rtt=$(farsight_rtt "$size")
  d_rate=$(ddsperf_rate "$size"); b_rate=$(farsight_rate "$size" --bare); f_rate=$(farsight_rate "$size")
  printf '%-6s | %10sus %10sus %10sus %6s %6s | %12s %12s %12s %6s %6s\n' "$name" "$d_rtt" "$b_rtt" "$f_rtt" \
    "$(ratio "$f_rtt" "$d_rtt")" "$(ratio "$f_rtt" "$b_rtt")" "$d_rate" "$b_rate" "$f_rate" \
    "$(ratio "$f_rate" "$d_rate")" "$(ratio "$f_rate" "$b_rate")"
  echo "bench=bus size=$name ddsperf_rtt_p50_us=$d_rtt bare_rtt_p50_us=$b_rtt farsight_rtt_p50_us=$f_rtt rtt_ratio_ddsperf=$(ratio "$f_rtt" "$d_rtt") rtt_ratio_bare=$(ratio "$f_rtt" "$b_rtt") ddsperf_MBps=$d_rate bare_MBps=$b_rate farsight_MBps=$f_rate throughput_ratio_ddsperf=$(ratio "$f_rate" "$d_rate") throughput_ratio_bare=$(ratio "$f_rate" "$b_rate")" >>"$tmp/kv.txt"
done
cat "$tmp/kv.txt"
