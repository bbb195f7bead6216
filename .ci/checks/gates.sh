#!/usr/bin/env bash
# Performance gates (issue 8) on the recorded instances in benches/instances/:
# solver work counts (deterministic: node / iteration limits, no wall clock) and
# callgrind instruction counts, each against its committed baseline in
# benches/baseline/. Thresholds are in benches/gates.toml. After an intended
# change: `cargo run --release -- gate work --update` (and/or
# `gate instructions --update`) and commit the baseline.
set -euo pipefail
if ! command -v valgrind >/dev/null; then
  apt-get install -y valgrind >/dev/null
fi
cargo build --release -p ecoshift
t0=$(date +%s)
cargo run --release -q -- gate work
t1=$(date +%s)
cargo run --release -q -- gate instructions
t2=$(date +%s)
echo "gates: work $((t1 - t0)) s, instructions $((t2 - t1)) s"
