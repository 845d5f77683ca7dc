#!/bin/sh
# Segmentation accuracy on simulated flights (issue 4): the README's table.
# Usage: scripts/eval_segment.sh [FLIGHTS_PER_CONDITION] [SEED]   (defaults 1000, 2)
set -eu
cd "$(dirname "$0")/.."
exec cargo run --release --example eval_segment -- \
    --flights "${1:-1000}" --seed "${2:-2}" --solvers exact,ga --min-segment 0.25
