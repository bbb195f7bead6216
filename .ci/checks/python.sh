#!/usr/bin/env bash
# External controllers (issue 28): installs the Python package and what its
# examples need, runs its unit tests (casadi required: a missing casadi fails
# instead of skipping), then the CasADi + IPOPT NMPC closed loop through strategy
# `external` against the in-process `nmpc` (within 0.5 % Wh/km, 0 collisions),
# whose transcript is validated against docs/protocol.schema.json.
set -euo pipefail
cd "$(dirname "$0")/../.."
python3 -m pip install --quiet casadi==3.8.2 numpy jsonschema==4.26.0
python3 -m pip install --quiet ./python
ECOSHIFT_REQUIRE_CASADI=1 python3 -m unittest discover -s python/tests -v 2>&1 | tail -5
cargo test --release -p ecoshift-tests --features python-controllers --test external_python -- --nocapture
