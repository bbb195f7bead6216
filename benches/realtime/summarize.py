#!/usr/bin/env python3
"""Summarize `miqp_probe` CSVs (PROBE_CSV=...) as a Markdown solve-time table.

Usage: summarize.py LABEL=FILE.csv [LABEL=FILE.csv ...]

One row per (label, vehicle): instances, solve time p50/p95/p99/max [ms],
statuses, relative gap p50/max at the end, nodes p50/max, relaxations mean, interior-point iterations per
relaxation. The instance column is `<id>__<vehicle>` as the probe writes it.
"""
import csv
import sys
from collections import Counter, defaultdict


def pct(xs, q):
    xs = sorted(xs)
    if not xs:
        return float("nan")
    i = min(len(xs) - 1, max(0, int(round(q * (len(xs) - 1)))))
    return xs[i]


def main() -> int:
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    print("| run | vehicle | instances | p50 ms | p95 | p99 | max | statuses | gap p50 / max | nodes p50 / max | relaxations mean | iterations / relaxation |")
    print("|---|---|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|")
    for arg in sys.argv[1:]:
        label, path = arg.split("=", 1)
        groups = defaultdict(list)
        with open(path, newline="") as f:
            for row in csv.DictReader(f):
                groups[row["instance"].split("__")[-1]].append(row)
        for veh, rows in sorted(groups.items()):
            t = [1e3 * float(r["time_s"]) for r in rows]
            nodes = [int(r["nodes"]) for r in rows]
            relax = [int(r["relaxations"]) for r in rows]
            its = [int(r.get("iterations") or 0) for r in rows]
            st = Counter(r["status"] for r in rows)
            sts = ", ".join(f"{k} {v}" for k, v in sorted(st.items()))
            ipr = sum(its) / max(sum(relax), 1)
            gaps = []
            for r in rows:
                if r["objective"]:
                    f, b = float(r["objective"]), float(r["bound"])
                    gaps.append(max(0.0, f - b) / max(abs(f), 1.0))
            gap = f"{pct(gaps, .5):.1e} / {max(gaps):.1e}" if gaps else "-"
            gap += f" ({len(rows) - len(gaps)} without incumbent)" if len(gaps) < len(rows) else ""
            print(f"| {label} | {veh} | {len(rows)} | {pct(t, .5):.0f} | {pct(t, .95):.0f} | {pct(t, .99):.0f} | {max(t):.0f} | {sts} | {gap} | {pct(nodes, .5)} / {max(nodes)} | {sum(relax) / len(rows):.1f} | {ipr:.1f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
