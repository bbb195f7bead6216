#!/usr/bin/env python3
"""Compares two gathered results dirs (results/<exp>/ of a sharded and of a
single-process bench): runs.csv and cycles.csv must be identical apart from the
timing columns, which are measured wall times (and over_budget, a count of
measured solve times above the budget). Exit 1 on any difference.

usage: compare_runs.py RESULTS_A RESULTS_B"""
import csv
import sys

TIMING = {
    "runs.csv": {"wall_s", "solve_mean_ms", "solve_p50_ms", "solve_p95_ms",
                 "solve_p99_ms", "solve_max_ms", "build_mean_ms", "over_budget"},
    "cycles.csv": {"build_s", "solve_s"},
}


def load(path, drop):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    cols = [c for c in (rows[0].keys() if rows else []) if c not in drop]
    dropped = sorted(c for c in (rows[0].keys() if rows else []) if c in drop)
    return cols, [{c: r[c] for c in cols} for r in rows], dropped


def main(a, b):
    import os
    for d in (a, b):
        for name in TIMING:
            if not os.path.isfile(f"{d}/{name}"):
                print(f"MISMATCH: {d}/{name} does not exist (not gathered?)")
                return 1
    bad = 0
    for name, drop in TIMING.items():
        ca, ra, dropped = load(f"{a}/{name}", drop)
        cb, rb, _ = load(f"{b}/{name}", drop)
        if ca != cb:
            print(f"{name}: columns differ:\n  {ca}\n  {cb}")
            bad += 1
            continue
        if len(ra) != len(rb):
            print(f"{name}: {len(ra)} rows vs {len(rb)}")
            bad += 1
        diffs = [(i, c, x[c], y[c]) for i, (x, y) in enumerate(zip(ra, rb))
                 for c in ca if x[c] != y[c]]
        for i, c, x, y in diffs[:20]:
            print(f"{name}: row {i} ({ra[i].get('key', '')}) column {c}: {x!r} vs {y!r}")
        bad += bool(diffs)
        print(f"{name}: {len(ra)} rows, {len(ca)} columns compared (timing columns "
              f"{dropped} excluded): "
              f"{'identical' if not diffs and len(ra) == len(rb) else f'{len(diffs)} differences'}")
    _, ra, _ = load(f"{a}/runs.csv", set())
    _, rb, _ = load(f"{b}/runs.csv", set())
    ka = {r["key"]: r for r in ra}
    kb = {r["key"]: r for r in rb}
    if set(ka) != set(kb):
        print(f"keys differ: only in A {sorted(set(ka) - set(kb))}, only in B {sorted(set(kb) - set(ka))}")
        bad += 1
    same_e = all(ka[k]["energy_wh"] == kb[k]["energy_wh"] for k in ka if k in kb)
    same_s = all(ka[k]["statuses"] == kb[k]["statuses"] for k in ka if k in kb)
    same_ok = all(ka[k]["ok"] == kb[k]["ok"] for k in ka if k in kb)
    print(f"{len(ka)} keys; same keys: {set(ka) == set(kb)}, same energies: {same_e}, "
          f"same statuses: {same_s}, same ok: {same_ok}")
    bad += not (same_e and same_s and same_ok)
    if bad:
        print("MISMATCH")
        return 1
    print("MATCH")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1], sys.argv[2]))
