#!/usr/bin/env bash
# Full-horizon (10 s, N = 50) cross-check with SCIP (issue 13), beside the 1 s
# check of scip.sh: the single-speed instances of benches/verification/ that SCIP
# proves fastest (15-22 s each offline; the three-speed full horizon is beyond
# SCIP's reach in minutes, see benches/verification/README.md). Our B&B must agree
# with SCIP's optimum within 1e-4 relative on every one, and both must prove all.
set -euo pipefail
cd "$(dirname "$0")/../.."
python3 -m pip install --quiet pyscipopt==6.3.0
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
IDS=(cycles-udds-c0713 paper-sumo-run-01-c0045 th55-like-run-01-c0837 cycles-udds-c0631 cycles-udds-c0731)
printf 'formulation = { cutoff = "sos2", mccormick = "motor-box" }\nfixed_gear_starts_when_warm = true\n' > "$dir/paper.toml"
cargo build --release
cargo build --release -p ecoshift-strategies --example miqp_probe
mkdir -p "$dir/mps"
bin="${CARGO_TARGET_DIR:-target}/release"
for id in "${IDS[@]}"; do
  "$bin/ecoshift" instances export --id "$id" --vehicle single-speed --settings "$dir/paper.toml" --into "$dir/mps"
done
list=$(IFS=,; echo "${IDS[*]}")
PROBE_CSV="$dir/ours.csv" "$bin/examples/miqp_probe" single-speed 60 "$list" paper
OMP_NUM_THREADS=1 python3 .ci/scip_full_horizon.py solve "$dir/mps" --csv "$dir/scip.csv" --time-limit 300
python3 .ci/scip_full_horizon.py compare --scip "$dir/scip.csv" --ours "$dir/ours.csv" \
  --min-instances ${#IDS[@]} --min-proved ${#IDS[@]}
