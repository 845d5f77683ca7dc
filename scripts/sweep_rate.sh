#!/usr/bin/env bash
# Flights per second per core of one sweep shard, as a Slurm array task flies it: plans a
# one-cell sweep of the default scenario (one shard of $FLIGHTS flights, default 200, the
# default shard size), flies it on one thread, and prints the flights per CPU second (load on a
# shared machine slows the wall clock more than the CPU time) and per wall second.
#   bash scripts/sweep_rate.sh                 # liberzon, disturbed
#   STRATEGY=benelli CONDITION=undisturbed bash scripts/sweep_rate.sh
set -euo pipefail
cd "$(dirname "$0")/.."
MOTHNAV=${MOTHNAV:-target/release/mothnav}
[ -x "$MOTHNAV" ] || cargo build --release --bin mothnav
FLIGHTS=${FLIGHTS:-200}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat >"$tmp/spec.toml" <<SPEC
seed = 1
flights = $FLIGHTS
shard_flights = $FLIGHTS
strategies = ["${STRATEGY:-liberzon}"]
conditions = ["${CONDITION:-disturbed}"]
SPEC
"$MOTHNAV" sweep plan "$tmp/spec.toml" --out "$tmp/sweep" >/dev/null
TIMEFORMAT='%R %U %S'
times=$( { time RAYON_NUM_THREADS=1 "$MOTHNAV" sweep run "$tmp/sweep" --shard 0 >/dev/null 2>&1; } 2>&1 )
read -r wall user sys <<<"$times"
awk -v n="$FLIGHTS" -v w="$wall" -v u="$user" -v s="$sys" -v load="$(cut -d' ' -f1 /proc/loadavg)" 'BEGIN {
  printf "one shard, %d flights, one thread: %.2f s CPU, %.2f s wall (load %s)\n", n, u + s, w, load
  printf "%.1f flights per CPU second (per core), %.1f per wall second\n", n / (u + s), n / w
}'
