#!/usr/bin/env bash
# Regenerates scenarios/paper-sumo/run-01 with the pinned SUMO (scenarios/requirements.txt)
# and fails unless it matches the committed files. gzip bytes may differ with the
# zlib build, so a .gz that differs is compared on its decompressed content.
# Also checks that the generator, when SUMO is missing, fails saying how to install it.
# Usage: bash .ci/regenerate_check.sh [run-name]   (default run-01)
set -euo pipefail
cd "$(dirname "$0")/.."
RUN="${1:-run-01}"
SUITE=paper-sumo

python3 -m pip install --quiet --disable-pip-version-check --root-user-action=ignore \
    -r scenarios/requirements.txt

# 0. The generator's own unit tests (no SUMO needed).
python3 -m unittest discover -s scenarios/generate

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# 1. Missing SUMO: hide the eclipse-sumo package and SUMO_HOME.
mkdir -p "$tmp/nosumo/sumo"
echo 'raise ImportError("hidden by regenerate_check.sh")' > "$tmp/nosumo/sumo/__init__.py"
if out="$(env -u SUMO_HOME PYTHONPATH="$tmp/nosumo" \
        python3 scenarios/generate/generate.py "$SUITE" --run "$RUN" --out "$tmp/x" 2>&1)"; then
    echo "FAIL: generator succeeded without SUMO"; exit 1
fi
if ! grep -q "pip install" <<<"$out"; then
    echo "FAIL: missing-SUMO message does not say how to install it:"; echo "$out"; exit 1
fi
echo "ok: without SUMO the generator fails with: $(head -1 <<<"$out")"

# 2. Regenerate and compare.
t0=$(python3 -c "import time; print(time.time())")
python3 scenarios/generate/generate.py "$SUITE" --run "$RUN" --out "$tmp/out"
t1=$(python3 -c "import time; print(time.time())")
new="$tmp/out/$SUITE/$RUN"
old="${COMMITTED_ROOT:-scenarios}/$SUITE/$RUN"  # COMMITTED_ROOT: to test this check itself
fail=0
files="$( { (cd "$old" && find . -type f); (cd "$new" && find . -type f); } | sort -u)"
for f in $files; do
    if [[ ! -f "$old/$f" ]]; then echo "DIFF: $f is generated but not committed"; fail=1; continue; fi
    if [[ ! -f "$new/$f" ]]; then echo "DIFF: $f is committed but not generated"; fail=1; continue; fi
    if cmp -s "$old/$f" "$new/$f"; then
        echo "same bytes:   $f"
    elif [[ "$f" == *.gz ]] && cmp -s <(gzip -dc "$old/$f") <(gzip -dc "$new/$f"); then
        echo "same content: $f (gzip bytes differ)"
    else
        echo "DIFF: $f"; diff <(gzip -dcf "$old/$f") <(gzip -dcf "$new/$f") | head -20 || true
        fail=1
    fi
done
python3 -c "print('regenerated $SUITE/$RUN in %.1f s' % ($t1 - $t0))"
if [[ $fail -ne 0 ]]; then
    echo "FAIL: regenerated $SUITE/$RUN differs from the committed files"
    exit 1
fi
echo "ok: $SUITE/$RUN regenerates to the committed files"

# 3. The noise-floor replay (scenarios/generate/noise_floor.py) lines up with the
# committed run: SUMO's saved state at T holds the FCD of T - 0.1 s, and a replay
# off by one step departs by ~1.5 m already at 1 s.
python3 scenarios/generate/noise_floor.py "$SUITE" --run "$RUN" --replicates 2 \
    --max-replay-error-m 0.2 --out "$tmp/floor.md"
grep "replay − committed" "$tmp/floor.md"
echo "ok: the noise-floor replay of $SUITE/$RUN follows the committed run"
