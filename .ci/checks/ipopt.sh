#!/usr/bin/env bash
# IPOPT gate (issue 6): installs Debian's IPOPT 3.11, runs the `ipopt` feature's
# tests, then solves recorded MPC instances with both SQP and IPOPT and fails
# unless every objective pair agrees within 1e-4 relative (>= 20 instances).
# Instance sets: strategies/tests/data/nlp_instances (always) and
# benches/instances (when present); or the directories given as arguments.
set -euo pipefail
if ! pkg-config --exists ipopt 2>/dev/null; then
  apt-get install -y -qq coinor-libipopt-dev pkg-config >/dev/null \
    || { apt-get update -qq && apt-get install -y -qq coinor-libipopt-dev pkg-config >/dev/null; }
fi
cargo test -p ecoshift-strategies --features ipopt --test nmpc_ipopt
dirs=("$@")
if [ ${#dirs[@]} -eq 0 ]; then
  dirs=(strategies/tests/data/nlp_instances)
  if compgen -G "benches/instances/*.json" >/dev/null; then dirs+=(benches/instances); fi
fi
for d in "${dirs[@]}"; do
  echo "-- SQP vs IPOPT on $d"
  cargo run --release -q -p ecoshift-strategies --features ipopt --example nmpc_ipopt_compare -- "$d" --tol 1e-4 --min 20
done
