#!/usr/bin/env bash
# Export the full-horizon (10 s, N = 50) verification instances of issue 13 as MPS
# for both vehicles into DIR (default /tmp/fullh/mps), in the paper's structure
# (`Formulation::paper()`: McCormick over the motor's (w, T) box, the cutoff's
# own SOS2 set; the default until issue 13 and the formulation the committed
# SCIP CSV was made with):
#   benches/verification/export.sh [DIR]
# writes DIR/<id>__<vehicle>.mps, 18 ids x 2 vehicles = 36 files (~MBs each; keep
# them out of the repository). Builds once with `cargo build --release`, then
# calls the binary directly so that the 36 exports do not re-check the build.
set -euo pipefail
cd "$(dirname "$0")/../.."
DIR="${1:-/tmp/fullh/mps}"
VEHICLES=(three-speed single-speed)
# 3 per situation, mixing paper-sumo runs, th55-like, udds and hwfet
# (the recorded set has no paper-sumo stop and no drive-cycle red-light approach).
IDS=(
  # stop
  cycles-hwfet-c0000 cycles-udds-c0631 th55-like-run-01-c0837
  # launch
  paper-sumo-run-01-c0045 cycles-udds-c0731 th55-like-run-01-c0911
  # red-light-approach
  paper-sumo-run-01-c0085 paper-sumo-run-07-c0025 th55-like-run-01-c0885
  # braking
  paper-sumo-run-04-c0016 cycles-udds-c0713 th55-like-run-01-c0656
  # following
  paper-sumo-run-07-c0094 cycles-hwfet-c0447 th55-like-run-01-c0428
  # cruise
  paper-sumo-run-01-c0049 cycles-hwfet-c0752 th55-like-run-01-c0844
)
mkdir -p "$DIR"
SETTINGS=$(mktemp)
trap 'rm -f "$SETTINGS"' EXIT
printf 'formulation = { cutoff = "sos2", mccormick = "motor-box" }\nfixed_gear_starts_when_warm = true\n' > "$SETTINGS"
cargo build --release
BIN="${CARGO_TARGET_DIR:-target}/release/ecoshift"
for id in "${IDS[@]}"; do
  for v in "${VEHICLES[@]}"; do
    "$BIN" instances export --id "$id" --vehicle "$v" --settings "$SETTINGS" --out "$DIR"
  done
done
echo "exported $(( ${#IDS[@]} * ${#VEHICLES[@]} )) MPS files to $DIR"
