#!/usr/bin/env python3
"""The noise floor of lead prediction on a SUMO suite: how well *any* predictor
could do that knows the whole simulator state but not its random numbers.

    python3 scenarios/generate/noise_floor.py paper-sumo [--replicates 30] [--run NAME]
        [--out reports/prediction/paper-sumo/noise-floor.md]

Krauss drivers dawdle at random (sigma 0.2..0.7 on our suites), so the lead's
position 10 s ahead is a random variable even given everything a perfect
observer could know at t: every vehicle's position, speed, speed factor, sigma
and headway, the signal plans. Its conditional variance is the least mean
squared error any predictor can reach (the conditional mean attains it), so

    floor RMSE(h) = sqrt( mean over prediction times t of Var[x_lead(t + h) | state(t)] ).

Measured by replaying the committed run with the pinned SUMO (through libsumo):
at each prediction time t of `prediction eval`'s protocol (every 1 s from the
ego's first sample, scored while t + 10 s is within the lead's trace) the full
state is saved (without its random-number state), then reloaded `replicates`
times and simulated 10 s; SUMO's generators carry on from where they were, so
every replicate draws fresh dawdling. Var is the replicates' sample variance
(ddof 1). The ego (v10) is in SUMO's simulation behind the lead and cannot
affect it. Deterministic: the same run, replicates and SUMO version give the
same table.
"""

import argparse
import gzip
import math
import os
import shutil
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import sumo_run  # noqa: E402

HORIZONS = list(range(1, 11))
CYCLE_S = 1.0
STEP_S = 0.1


def read_manifest_ids(run_dir):
    """(lead, ego) ids from the run's manifest.toml."""
    import tomllib

    with open(os.path.join(run_dir, "manifest.toml"), "rb") as f:
        m = tomllib.load(f)
    return m["lead"], m["ego"]


def tracks(fcd, ids):
    """{id: [(time, x)]} of the vehicles `ids` in an FCD file (a path or an open file)."""
    out = {i: [] for i in ids}
    for _, el in ET.iterparse(fcd, events=("end",)):
        if el.tag != "timestep":
            continue
        t = float(el.get("time"))
        for v in el.iter("vehicle"):
            if v.get("id") in out:
                out[v.get("id")].append((t, float(v.get("x"))))
        el.clear()
    return out


def trace_bounds(run_dir, lead, ego):
    """(ego's first time, lead's last time) in the committed FCD."""
    with gzip.open(os.path.join(run_dir, "fcd.xml.gz")) as f:
        tr = tracks(f, (lead, ego))
    if not tr[ego] or not tr[lead]:
        raise RuntimeError(f"{run_dir}: fcd.xml.gz lacks {ego} or {lead}")
    return tr[ego][0][0], tr[lead][-1][0]


def prediction_times(t_start, t_end):
    """The scored prediction times of `prediction eval` (prediction/src/eval.rs)."""
    out, k = [], 0
    while True:
        t = t_start + k * CYCLE_S
        if t + HORIZONS[-1] > t_end + 1e-9:
            return out
        out.append(round(t, 1))
        k += 1


def steps_to(t):
    return int(round(t / STEP_S))


def floor_of_run(run_dir, replicates):
    """{h: [conditional variance per prediction time]} for one run."""
    import libsumo as ls

    lead, ego = read_manifest_ids(run_dir)
    t_start, t_end = trace_bounds(run_dir, lead, ego)
    times = prediction_times(t_start, t_end)
    work = tempfile.mkdtemp(prefix="ecoshift-floor-")
    try:
        for name in os.listdir(os.path.join(run_dir, "sumo")):
            shutil.copyfile(os.path.join(run_dir, "sumo", name), os.path.join(work, name))
        sumo_run.run("netconvert", ["-c", "net.netccfg"], work)
        # The states come from the pinned `sumo` binary, which reproduces the
        # committed run exactly; libsumo only replays them (from the same seed
        # it draws a different realization of its own).
        # SUMO saves a state at time T before it executes step T: it holds what
        # the FCD reports at T - STEP_S. So the state known at FCD time t is the
        # one saved at t + STEP_S, and the replay's FCD time is its clock - STEP_S.
        stamps = ",".join(f"{t + STEP_S:.1f}" for t in times)
        sumo_run.run("sumo", ["-c", "run.sumocfg", "--fcd-output", "fcd.xml",
                              "--save-state.times", stamps,
                              "--save-state.prefix", "state", "--save-state.suffix", ".xml"], work)
        states = {}
        for name in os.listdir(work):
            if name.startswith("state_") and name.endswith(".xml"):
                saved = float(name[len("state_"):-len(".xml")])
                states[round(saved - STEP_S, 1)] = os.path.join(work, name)
        missing = [t for t in times if t not in states]
        if missing:
            raise RuntimeError(f"{run_dir}: sumo saved no state at t = {missing[:3]}")
        committed = {steps_to(t): x for t, x in tracks(os.path.join(work, "fcd.xml"), (lead,))[lead]}
        ls.start([sumo_run.sumo_bin("sumo"), "-c", os.path.join(work, "run.sumocfg"),
                  "--fcd-output", os.devnull,  # run.sumocfg asks for one; nothing reads it
                  "--no-step-log", "true", "--no-warnings", "true"])
        var = {h: [] for h in HORIZONS}
        bias = {h: [] for h in HORIZONS}
        for t in times:
            samples = {h: [] for h in HORIZONS}
            for _ in range(replicates):
                ls.simulation.loadState(states[t])
                for h in HORIZONS:
                    ls.simulationStep(t + h + STEP_S)
                    samples[h].append(ls.vehicle.getPosition(lead)[0])
            for h in HORIZONS:
                xs = samples[h]
                m = sum(xs) / len(xs)
                var[h].append(sum((x - m) ** 2 for x in xs) / (len(xs) - 1))
                bias[h].append(m - committed[steps_to(t + h)])
        ls.close()
        return var, bias
    finally:
        shutil.rmtree(work, ignore_errors=True)


def rms(xs):
    return math.sqrt(sum(x * x for x in xs) / len(xs))


def to_markdown(suite, per_run, replicates, seconds):
    pooled_var = {h: [] for h in HORIZONS}
    pooled_bias = {h: [] for h in HORIZONS}
    for var, bias in per_run.values():
        for h in HORIZONS:
            pooled_var[h] += var[h]
            pooled_bias[h] += bias[h]
    n = len(pooled_var[HORIZONS[0]])
    head = " | ".join(f"{h} s" for h in HORIZONS)
    rule = "---:|" * len(HORIZONS)
    lines = [
        f"# Noise floor of lead prediction: `{suite}`",
        "",
        f"Generated by `python3 scenarios/generate/noise_floor.py {suite} --replicates {replicates}` "
        f"with SUMO {sumo_run.sumo_version()} in {seconds:.0f} s (method: the script's docstring).",
        "",
        f"{len(per_run)} run(s), {n} prediction times, {replicates} replicates each.",
        "",
        "Least achievable RMSE of the lead's position [m] at each horizon, for a predictor",
        "that knows the simulator's whole state at t but not its random numbers:",
        "",
        f"| run | {head} |",
        f"|---|{rule}",
    ]
    for name, (var, _) in sorted(per_run.items()):
        cells = " | ".join(f"{math.sqrt(sum(var[h]) / len(var[h])):.2f}" for h in HORIZONS)
        lines.append(f"| {name} | {cells} |")
    cells = " | ".join(f"**{math.sqrt(sum(pooled_var[h]) / n):.2f}**" for h in HORIZONS)
    lines.append(f"| pooled | {cells} |")
    lines += [
        "",
        "Check of the replay: RMS difference [m] between the replicates' mean and the",
        "committed run's lead, pooled (the committed run is one more draw, so this is",
        "about the floor when the replay reproduces SUMO's dynamics):",
        "",
        f"| | {head} |",
        f"|---|{rule}",
        "| replay − committed | " + " | ".join(f"{rms(pooled_bias[h]):.2f}" for h in HORIZONS) + " |",
    ]
    return "\n".join(lines) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("suite", help="a SUMO suite under scenarios/, e.g. paper-sumo")
    ap.add_argument("--run", help="one run (default: every run of the suite)")
    ap.add_argument("--replicates", type=int, default=30)
    ap.add_argument("--out", help="markdown file to write (default: print)")
    ap.add_argument("--max-replay-error-m", type=float,
                    help="fail when the replicates' mean departs from the committed run by more "
                         "than this RMS [m] at 1 s (checks that states and steps line up)")
    a = ap.parse_args(argv)
    if a.replicates < 2:
        sys.exit("error: --replicates must be at least 2 (a variance needs two samples)")
    try:
        import libsumo  # noqa: F401
    except ImportError:
        sys.exit("error: libsumo is not installed: pip install -r scenarios/requirements.txt")
    try:
        sumo_run.sumo_bin("sumo")
    except sumo_run.SumoMissing as e:
        sys.exit(f"error: {e}")
    root = os.path.join(os.path.dirname(HERE), a.suite)
    if not os.path.isdir(root):
        sys.exit(f"error: no suite `{a.suite}` under {os.path.dirname(HERE)}")
    runs = sorted(d for d in os.listdir(root) if os.path.isdir(os.path.join(root, d, "sumo")))
    if a.run:
        if a.run not in runs:
            sys.exit(f"error: suite {a.suite} has no SUMO run `{a.run}` (runs: {', '.join(runs)})")
        runs = [a.run]
    t0 = time.monotonic()
    per_run = {}
    for name in runs:
        t1 = time.monotonic()
        per_run[name] = floor_of_run(os.path.join(root, name), a.replicates)
        var, bias = per_run[name][0][HORIZONS[-1]], per_run[name][1][HORIZONS[-1]]
        print(f"{a.suite}/{name}: floor RMSE@10s {math.sqrt(sum(var) / len(var)):.2f} m, "
              f"replay - committed {rms(bias):.2f} m ({len(var)} times, "
              f"{time.monotonic() - t1:.1f} s)", file=sys.stderr, flush=True)
    md = to_markdown(a.suite, per_run, a.replicates, time.monotonic() - t0)
    if a.max_replay_error_m is not None:
        first = [b for _, bias in per_run.values() for b in bias[HORIZONS[0]]]
        if rms(first) > a.max_replay_error_m:
            sys.exit(f"error: the replay departs from the committed run by {rms(first):.2f} m "
                     f"RMS at {HORIZONS[0]} s (allowed {a.max_replay_error_m} m)")
    if a.out:
        tmp = a.out + ".tmp"
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(md)
        os.replace(tmp, a.out)
    else:
        sys.stdout.write(md)


if __name__ == "__main__":
    main()
