#!/usr/bin/env python3
"""Full-horizon (10 s, N = 50) cross-check of our MIQP against SCIP (issue 13).

  scip_full_horizon.py solve DIR --csv OUT.csv [--time-limit 120] [--list LIST.txt]
  scip_full_horizon.py compare --scip OUT.csv --ours OURS.csv [--md TABLE.md]

`solve`: SCIP (pyscipopt, `pip install pyscipopt==6.3.0`, not installed by this
script) solves every DIR/*.mps (written by `cargo run --release -- instances
export`) with `limits/gap 1e-7`, `limits/absgap 1e-9`, one thread and the given
time limit; SCIP's other settings are its defaults. One row per instance goes to
OUT.csv: instance (the MPS stem, `<id>__<vehicle>`), vehicle, situation,
scip_status, scip_primal (empty without a solution), scip_dual_bound,
scip_time_s, scip_nodes, scip_note. Each instance runs in a child process; when
SCIP stops with an error (e.g. "unresolved numerical troubles in LP"), it is
retried with randomization/randomseedshift 1..--retries (2), then once with
SCIP's numerics emphasis (all limits as above), and scip_note says so; if every
attempt fails the status is "error" (bounds kept when SCIP still
reports them; an "error" row never counts as proved; --redo-errors solves such
rows again). The run resumes: instances already in OUT.csv are
skipped, and OUT.csv is rewritten atomically (temp file + rename) after each
instance, so it can be killed and restarted at any time. The situation comes from
a saved `cargo run --release -- instances list` output (--list), else from the
"situation" field of benches/instances/<id>.json (--instances-dir).

`compare`: merges OUT.csv with our solver's CSV (columns instance, status,
objective, bound, time_s, nodes; instance = the MPS stem) into a Markdown table
and a summary. SCIP "proves" an instance when its status is optimal or gaplimit
(gap 1e-7). Errors (exit status 1):
  * our objective below SCIP's dual bound by more than --bound-tol (1e-6)
    relative to max(|dual|, 1) (our "solution" would beat a proven bound);
  * our bound above SCIP's primal by more than --bound-tol (our bound would cut
    off a feasible point);
  * SCIP proved optimal, we claim optimal (status optimal or gap-reached, whose
    rel_gap default is 1e-4) and |ours - scip| / max(|scip|, 1) > --rtol (1e-4);
  * neither proved and the intervals [our bound, our objective] and
    [SCIP dual, SCIP primal] do not overlap (within --bound-tol);
  * one side infeasible and the other has a feasible point;
  * fewer than --min-instances (30) instances present on both sides.
Instances present on one side only are listed but are not errors.
"""
import argparse
import csv
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
SCIP_FIELDS = ["instance", "vehicle", "situation", "scip_status", "scip_primal",
               "scip_dual_bound", "scip_time_s", "scip_nodes", "scip_note"]
OURS_FIELDS = ["instance", "status", "objective", "bound", "time_s", "nodes"]
SCIP_PROVED = ("optimal", "gaplimit")
OURS_CLAIMS = ("optimal", "gap-reached")
INF = 1e20  # SCIP's infinity


# ---------------------------------------------------------------- helpers

def split_stem(stem: str):
    """`<id>__<vehicle>` -> (id, vehicle)."""
    if "__" in stem:
        i, v = stem.rsplit("__", 1)
        return i, v
    return stem, ""


def situations(list_file, instances_dir: Path) -> dict:
    """id -> situation, from a saved `instances list` output or the JSON files."""
    out = {}
    if list_file:
        text = sys.stdin.read() if str(list_file) == "-" else Path(list_file).read_text()
        for line in text.splitlines():
            parts = line.split()
            if len(parts) >= 2 and parts[0] != "id" and not re.match(r"^\d+$", parts[0]):
                out[parts[0]] = parts[1]
    elif instances_dir.is_dir():
        for p in sorted(instances_dir.glob("*.json")):
            try:
                d = json.loads(p.read_text())
                out[d.get("id", p.stem)] = d.get("situation", "")
            except (OSError, ValueError):
                pass
    return out


def read_csv(path: Path) -> list:
    if not path.exists():
        return []
    with path.open(newline="") as f:
        return list(csv.DictReader(f))


def write_csv_atomic(path: Path, fields, rows) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=fields, lineterminator="\n")
            w.writeheader()
            for r in rows:
                w.writerow({k: r.get(k, "") for k in fields})
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def num(s):
    """CSV cell -> float or None (empty / missing / nan)."""
    if s is None:
        return None
    s = str(s).strip()
    if s == "":
        return None
    try:
        v = float(s)
    except ValueError:
        return None
    return None if math.isnan(v) else v


def fmt_float(v) -> str:
    if v is None:
        return ""
    if math.isinf(v):
        return "inf" if v > 0 else "-inf"
    return repr(float(v))


# ---------------------------------------------------------------- solve

def solve_scip(path: Path, time_limit: float, mem_mb: float, seed_shift: int = 0,
               numerics: bool = False) -> dict:
    """Solve one MPS file in this process; SCIP errors become status "error"."""
    from pyscipopt import Model, SCIP_PARAMEMPHASIS  # here so `compare` needs no SCIP
    m = Model()
    m.hideOutput()
    m.readProblem(str(path))
    if numerics:  # first, so that the limits below override the emphasis
        m.setEmphasis(SCIP_PARAMEMPHASIS.NUMERICS)
    m.setParam("limits/time", time_limit)
    m.setParam("limits/gap", 1e-7)
    m.setParam("limits/absgap", 1e-9)
    m.setParam("limits/memory", mem_mb)
    m.setParam("parallel/maxnthreads", 1)
    m.setParam("lp/threads", 1)
    if seed_shift:
        m.setParam("randomization/randomseedshift", seed_shift)
    error = None
    try:
        m.optimize()
    except Exception as e:  # pyscipopt raises on SCIP errors, e.g. "error in LP solver!"
        error = str(e)

    def safe(f, default=None):
        try:
            return f()
        except Exception:
            return default

    status = "error" if error else m.getStatus()
    primal = safe(lambda: m.getPrimalbound() if m.getNSols() > 0 else None)
    dual = safe(m.getDualbound)
    if dual is not None and abs(dual) >= INF:
        dual = math.copysign(math.inf, dual)
    return {"status": status, "primal": primal, "dual": dual,
            "time": safe(m.getSolvingTime, float("nan")), "nodes": safe(m.getNNodes, -1),
            "error": error}


def solve_isolated(path: Path, a, seed_shift: int, numerics: bool = False) -> dict:
    """solve_scip in a child process, so that a SCIP crash or leak cannot end the run."""
    cmd = [sys.executable, str(Path(__file__).resolve()), "_one", str(path),
           "--time-limit", repr(a.time_limit), "--memory-mb", repr(a.memory_mb),
           "--seed-shift", str(seed_shift)] + (["--numerics"] if numerics else [])
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, text=True,
                           timeout=2 * a.time_limit + 600)
    except subprocess.TimeoutExpired:
        return {"status": "error", "primal": None, "dual": None, "time": float("nan"),
                "nodes": -1, "error": "child process timed out"}
    lines = [l for l in p.stdout.splitlines() if l.startswith("{")]
    if p.returncode != 0 or not lines:
        return {"status": "error", "primal": None, "dual": None, "time": float("nan"),
                "nodes": -1, "error": f"child process exited with {p.returncode}"}
    return json.loads(lines[-1])


def cmd_one(a) -> int:
    r = solve_scip(a.mps, a.time_limit, a.memory_mb, a.seed_shift, a.numerics)
    enc = lambda v: (None if v is None or math.isnan(v) else v if math.isfinite(v)
                     else "inf" if v > 0 else "-inf")
    r["primal"], r["dual"], r["time"] = enc(r["primal"]), enc(r["dual"]), enc(r["time"])
    print(json.dumps(r), flush=True)
    return 0


def cmd_solve(a) -> int:
    try:
        import pyscipopt
    except ImportError:
        sys.exit("scip_full_horizon: pyscipopt is not installed (`pip install pyscipopt==6.3.0`)")
    from pyscipopt import Model
    files = sorted(a.dir.glob("*.mps"))
    if not files:
        sys.exit(f"scip_full_horizon: no *.mps in {a.dir}")
    sit = situations(a.list, a.instances_dir)
    rows = read_csv(a.csv)
    if a.redo_errors:
        rows = [r for r in rows if r.get("scip_status") != "error"]
    done = {r["instance"] for r in rows}
    todo = [p for p in files if p.stem not in done]
    print(f"SCIP {Model().version()} (pyscipopt {pyscipopt.__version__}), "
          f"time limit {a.time_limit:g} s: {len(files)} MPS files, "
          f"{len(files) - len(todo)} already in {a.csv}, {len(todo)} to solve", flush=True)
    dec = lambda v: None if v is None or math.isnan(float(v)) else float(v)
    for k, mps in enumerate(todo, 1):
        iid, veh = split_stem(mps.stem)
        t0 = time.time()
        notes = []
        attempts = [(i, False) for i in range(a.retries + 1)]
        if a.numerics_fallback:
            attempts.append((0, True))
        for shift, numerics in attempts:
            what = "emphasis numerics" if numerics else f"randomseedshift {shift}"
            r = solve_isolated(mps, a, shift, numerics)
            if r["status"] != "error":
                break
            notes.append(f"{what}: {r['error']}")
            print(f"    {mps.stem}: SCIP error with {what}: {r['error']}", flush=True)
        if notes and r["status"] != "error":
            notes.append(f"then solved with {what}")
        primal, dual = dec(r["primal"]), dec(r["dual"])
        secs, nodes = dec(r["time"]), int(r["nodes"])
        secs_txt = "?" if secs is None else f"{secs:.2f}"
        rows.append({
            "instance": mps.stem, "vehicle": veh, "situation": sit.get(iid, ""),
            "scip_status": r["status"], "scip_primal": fmt_float(primal),
            "scip_dual_bound": fmt_float(dual), "scip_time_s": "" if secs is None else f"{secs:.2f}",
            "scip_nodes": str(nodes), "scip_note": "; ".join(notes),
        })
        rows.sort(key=lambda r_: r_["instance"])
        write_csv_atomic(a.csv, SCIP_FIELDS, rows)
        print(f"[{k}/{len(todo)}] {mps.stem:48s} {r['status']:10s} primal {fmt_float(primal):>22s} "
              f"dual {fmt_float(dual):>22s} {secs_txt:>8s} s {nodes:9d} nodes "
              f"(wall {time.time() - t0:.1f} s)", flush=True)
    return 0


# ---------------------------------------------------------------- compare

def rel(a_, b_):
    return abs(a_ - b_) / max(abs(b_), 1.0)


def verdict(o, s, rtol, btol):
    """(verdict text, is_error, rel diff or None, scip proved?)"""
    os_, oo, ob = o["status"].strip(), num(o.get("objective")), num(o.get("bound"))
    ss, sp, sd = s["scip_status"].strip(), num(s.get("scip_primal")), num(s.get("scip_dual_bound"))
    proved = ss in SCIP_PROVED and sp is not None
    if ss == "infeasible" or os_ == "infeasible":
        if ss == "infeasible" and os_ == "infeasible":
            return "ok (both infeasible)", False, None, True
        if ss == "infeasible" and oo is not None:
            return "ERROR: SCIP infeasible, ours has a solution", True, None, True
        if os_ == "infeasible" and sp is not None:
            return "ERROR: ours infeasible, SCIP has a solution", True, None, proved
        return f"unclear (ours {os_}, SCIP {ss})", False, None, ss == "infeasible"
    errs = []
    # Bound validity, whatever either side proved.
    if oo is not None and sd is not None and math.isfinite(sd) and oo < sd - btol * max(abs(sd), 1.0):
        errs.append(f"ours objective below SCIP dual by {(sd - oo) / max(abs(sd), 1.0):.1e} rel")
    if ob is not None and sp is not None and ob > sp + btol * max(abs(sp), 1.0):
        errs.append(f"ours bound above SCIP primal by {(ob - sp) / max(abs(sp), 1.0):.1e} rel")
    d = None
    if proved and oo is not None:
        d = rel(oo, sp)
        if os_ in OURS_CLAIMS and d > rtol:
            errs.append(f"ours claims {os_} but rel diff {d:.2e} > {rtol:g}")
    elif os_ in OURS_CLAIMS and oo is not None and sp is not None and oo > sp + rtol * max(abs(sp), 1.0):
        errs.append(f"ours claims {os_} but SCIP primal is better by {(oo - sp) / max(abs(sp), 1.0):.2e} rel")
    if errs:
        return "ERROR: " + "; ".join(errs), True, d, proved
    if proved:
        if oo is None:
            return f"ok (SCIP optimal; ours {os_}, no solution)", False, None, True
        if os_ in OURS_CLAIMS:
            return f"ok (agree, {d:.1e})", False, d, True
        return f"ok (ours {os_} inside [dual, primal]; {d:.1e} from optimum)", False, d, True
    # SCIP did not prove: our answer must be consistent with its interval.
    if os_ in OURS_CLAIMS:
        if sp is None:
            return f"ok (ours {os_}, above SCIP dual; SCIP has no primal)", False, None, False
        better = ("ours primal better" if oo < sp else "SCIP primal better" if sp < oo
                  else "equal primals")
        return f"ok (ours {os_}, inside SCIP [dual, primal]; {better})", False, None, False
    lo_o = ob if ob is not None else -math.inf
    hi_o = oo if oo is not None else math.inf
    lo_s = sd if sd is not None else -math.inf
    hi_s = sp if sp is not None else math.inf
    lo, hi = max(lo_o, lo_s), min(hi_o, hi_s)
    if math.isfinite(hi) and lo > hi + btol * max(abs(hi), 1.0):
        return "ERROR: intervals do not overlap", True, None, False
    if oo is None and sp is None:
        better = "no primal on either side"
    elif sp is None or (oo is not None and oo < sp):
        better = "ours primal better"
    elif oo is None or sp < oo:
        better = "SCIP primal better"
    else:
        better = "equal primals"
    return f"ok (neither proved; intervals overlap; {better})", False, None, False


def cmd_compare(a) -> int:
    scip = {r["instance"]: r for r in read_csv(a.scip)}
    ours = {r["instance"]: r for r in read_csv(a.ours)}
    if not scip:
        sys.exit(f"scip_full_horizon: no rows in {a.scip}")
    if not ours:
        sys.exit(f"scip_full_horizon: no rows in {a.ours}")
    missing_cols = [c for c in OURS_FIELDS if c not in next(iter(ours.values()))]
    if missing_cols:
        sys.exit(f"scip_full_horizon: {a.ours} lacks columns {missing_cols}")
    sit = situations(None, a.instances_dir)
    both = sorted(set(scip) & set(ours))
    lines = ["| instance | situation | ours status | ours objective | ours bound | ours time [s] "
             "| SCIP status | SCIP primal | SCIP dual bound | SCIP time [s] | verdict |",
             "|---|---|---|---:|---:|---:|---|---:|---:|---:|---|"]
    n_proved, worst, errors = 0, 0.0, []
    n_both_proved = 0
    g = lambda v: "" if v is None else f"{v:.6f}"
    t = lambda v: "" if v is None else f"{v:.2f}"
    for inst in both:
        o, s = ours[inst], scip[inst]
        text, is_err, d, proved = verdict(o, s, a.rtol, a.bound_tol)
        n_proved += proved
        if proved and d is not None and o["status"].strip() in OURS_CLAIMS:
            n_both_proved += 1
            worst = max(worst, d)
        if is_err:
            errors.append(f"{inst}: {text}")
        situation = s.get("situation") or sit.get(split_stem(inst)[0], "")
        lines.append(
            f"| {inst} | {situation} | {o['status']} | {g(num(o.get('objective')))} | "
            f"{g(num(o.get('bound')))} | {t(num(o.get('time_s')))} | {s['scip_status']} | "
            f"{g(num(s.get('scip_primal')))} | {g(num(s.get('scip_dual_bound')))} | "
            f"{t(num(s.get('scip_time_s')))} | {text} |")
    if len(both) < a.min_instances:
        errors.append(f"only {len(both)} instances on both sides (need {a.min_instances})")
    if n_both_proved < a.min_proved:
        errors.append(f"only {n_both_proved} instances proved by both (need {a.min_proved})")
    only_s = sorted(set(scip) - set(ours))
    only_o = sorted(set(ours) - set(scip))
    summary = (f"**Summary:** {len(both)} instances compared; SCIP proved {n_proved}; "
               f"both proved {n_both_proved}, worst relative difference {worst:.2e} "
               f"(tolerance {a.rtol:g}); {len(errors)} error(s).")
    out = ["# Full-horizon MIQP vs SCIP", "", summary, ""] + lines + [""]
    if only_s:
        out.append(f"Only in the SCIP CSV (no ours row): {', '.join(only_s)}")
    if only_o:
        out.append(f"Only in the ours CSV (no SCIP row): {', '.join(only_o)}")
    for e in errors:
        out.append(f"- {e}")
    text = "\n".join(out).rstrip() + "\n"
    if a.md:
        a.md.parent.mkdir(parents=True, exist_ok=True)
        tmp = a.md.with_name(f".{a.md.name}.tmp")
        tmp.write_text(text)
        os.replace(tmp, a.md)
    print(text, end="")
    return 1 if errors else 0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="\n".join(__doc__.splitlines()[1:]))
    sub = ap.add_subparsers(dest="cmd", required=True)
    s = sub.add_parser("solve", help="solve DIR/*.mps with SCIP, resumably, into a CSV")
    s.add_argument("dir", type=Path)
    s.add_argument("--csv", type=Path, required=True)
    s.add_argument("--time-limit", type=float, default=120.0)
    s.add_argument("--memory-mb", type=float, default=8000.0)
    s.add_argument("--list", help="saved `instances list` output ('-' = stdin) for the situations")
    s.add_argument("--instances-dir", type=Path, default=REPO / "benches" / "instances")
    c = sub.add_parser("compare", help="merge the SCIP CSV with ours into a Markdown table")
    c.add_argument("--scip", type=Path, required=True)
    c.add_argument("--ours", type=Path, required=True)
    c.add_argument("--md", type=Path, help="also write the table here")
    c.add_argument("--rtol", type=float, default=1e-4)
    c.add_argument("--bound-tol", type=float, default=1e-6)
    c.add_argument("--min-instances", type=int, default=30)
    c.add_argument("--min-proved", type=int, default=0,
                   help="fail unless at least this many instances are proved by both solvers")
    c.add_argument("--instances-dir", type=Path, default=REPO / "benches" / "instances")
    s.add_argument("--retries", type=int, default=2,
                   help="after a SCIP error, retry with randomization/randomseedshift 1..N")
    s.add_argument("--no-numerics-fallback", dest="numerics_fallback", action="store_false",
                   help="do not try SCIP's numerics emphasis after the retries fail")
    s.add_argument("--redo-errors", action="store_true",
                   help="solve again the instances whose row has status error")
    one = sub.add_parser("_one")  # internal: one instance in a child process, JSON on stdout
    one.add_argument("mps", type=Path)
    one.add_argument("--time-limit", type=float, default=120.0)
    one.add_argument("--memory-mb", type=float, default=8000.0)
    one.add_argument("--seed-shift", type=int, default=0)
    one.add_argument("--numerics", action="store_true")
    a = ap.parse_args()
    return {"solve": cmd_solve, "compare": cmd_compare, "_one": cmd_one}[a.cmd](a)


if __name__ == "__main__":
    sys.exit(main())
