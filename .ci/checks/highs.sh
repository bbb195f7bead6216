#!/usr/bin/env bash
# Optional HiGHS comparator (issue 5, item 7): HiGHS (built from C++ source by
# highs-sys with cmake; bindgen needs libclang) solves the MIQP as a MILP with
# an outer-approximated objective; the feature's tests require its certified
# bracket [L, U] to contain our branch-and-bound optimum on tiny instances and
# on exported MPC instances. Release profile, like scip.sh, so the cached
# CARGO_TARGET_DIR shares the dependency builds and HiGHS is compiled once.
set -euo pipefail
# A no-op when both are installed; `apt-get update` only if the first try fails.
apt-get install -y --no-install-recommends cmake libclang-dev >/dev/null \
  || { apt-get update >/dev/null && apt-get install -y --no-install-recommends cmake libclang-dev >/dev/null; }
cargo test --release -p ecoshift-strategies --features highs --test highs_oa
