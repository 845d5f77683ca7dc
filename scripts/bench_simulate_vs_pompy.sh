#!/usr/bin/env bash
# `mothnav simulate` end to end (process start, simulation, writing tracks and flights) against
# pompy 0.1.1's agent-steps per second, side by side on this machine, on the pompy-equivalent
# scenario (benches/pompy_equivalent.toml; pompy's side: scripts/pompy_bench.py, vectorised
# queries, 100 agents sharing one plume). Prints agent-steps per second of each and the ratio,
# for CSV and for Parquet output, best of REPEATS runs.
#
#     bash scripts/bench_simulate_vs_pompy.sh [FLIGHTS]      # default 100 (one shared plume)
#
# Needs a Python with pompy and pyarrow:
#   python3 -m venv /tmp/pompy && /tmp/pompy/bin/pip install pompy==0.1.1 numpy scipy pyarrow
set -euo pipefail
cd "$(dirname "$0")/.."
FLIGHTS=${1:-100}
REPEATS=${REPEATS:-3}
PYTHON=${PYTHON:-/tmp/pompy/bin/python}
cargo build --release --quiet
BIN=target/release/mothnav
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT

pompy=$("$PYTHON" scripts/pompy_bench.py --seconds 10 --repeats 1 | "$PYTHON" -c 'import json,sys; print(json.load(sys.stdin)["a_agent_steps_per_s_wall"])')
for format in csv parquet; do
  best=""
  for _ in $(seq "$REPEATS"); do
    start=$(date +%s.%N)
    "$BIN" simulate --condition undisturbed --flights "$FLIGHTS" --config benches/pompy_equivalent.toml \
      --format "$format" --out "$OUT/$format" > /dev/null
    end=$(date +%s.%N)
    wall=$(echo "$end - $start" | bc -l)
    if [ -z "$best" ] || (( $(echo "$wall < $best" | bc -l) )); then best=$wall; fi
  done
  # Agent-steps = rows of the tracks table (flights that leave the tunnel stop early).
  if [ "$format" = csv ]; then
    rows=$(( $(wc -l < "$OUT/csv/tracks.csv") - 1 ))
  else
    rows=$("$PYTHON" -c "import pyarrow.parquet as pq; print(pq.read_metadata('$OUT/parquet/tracks.parquet').num_rows)")
  fi
  rate=$(echo "$rows / $best" | bc -l)
  printf 'mothnav simulate (%s, %s flights): %d agent-steps in %.3f s wall = %.3e agent-steps/s\n' "$format" "$FLIGHTS" "$rows" "$best" "$rate"
  printf 'pompy 0.1.1 (100 agents, vectorised): %.3e agent-steps/s wall\n' "$pompy"
  printf 'ratio (%s): %.1fx\n' "$format" "$(echo "$rate / $pompy" | bc -l)"
done
