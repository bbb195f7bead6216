"""A stdlib-only controller for the harness's protocol tests: `python3 controller.py MODE`.

MODE `gap` is a well-behaved constant-time-gap controller; `echo` parses each
cycle and replies a fixed one-step plan at once (the protocol-overhead benchmark,
`strategies/benches/external.rs`); every other mode misbehaves in one way, at
cycle AT (default 3):

  crash        exits with status 3 without replying
  hang         stops replying (sleeps forever)
  garbage      writes a line that is not JSON
  early-exit   exits 0 as if the run were over
  late         replies after twice the cycle's budget, once, then behaves
  error        replies an `error` message
  wrong-cycle  answers with another cycle's number
  bad-plan     replies a plan in gear 9 (valid protocol; the harness's plan check)
  bad-hello    answers hello with protocol 99
  chatty       writes 1 MB to stderr every cycle (must not block)
"""

import json
import sys
import time

MODE = sys.argv[1] if len(sys.argv) > 1 else "gap"
AT = int(sys.argv[2]) if len(sys.argv) > 2 else 3


def send(obj):
    sys.stdout.write(json.dumps(obj) + "\n")
    sys.stdout.flush()


def gap_plan(msg, spacing):
    ego, lead = msg["ego"], msg["lead"]
    gap = lead["pos_m"][0] - ego["pos_m"]
    want = spacing["d_min_m"] + 1.5 * ego["speed_m_s"]
    a = 0.25 * (gap - want) + 0.7 * (lead["speed_m_s"][0] - ego["speed_m_s"])
    a = max(-4.0, min(1.5, a))
    if ego["speed_m_s"] + a * 0.1 < 0:
        a = -ego["speed_m_s"] / 0.1
    return {"type": "plan", "cycle": msg["cycle"], "dt_s": 1.0, "accel_m_s2": [a],
            "status": "rule", "stats": {"extra": {"gap_m": gap}}}


spacing = None
late_done = False
for line in sys.stdin:
    msg = json.loads(line)
    kind = msg["type"]
    if kind == "hello":
        spacing = msg["grid"]["spacing"]
        print("hello from the test controller", file=sys.stderr, flush=True)
        send({"type": "ready", "protocol": 99 if MODE == "bad-hello" else 1,
              "name": f"test-{MODE}", "version": "1"})
        continue
    if kind == "end":
        print("end received", file=sys.stderr, flush=True)
        sys.exit(0)
    c = msg["cycle"]
    if MODE == "echo":
        send({"type": "plan", "cycle": c, "dt_s": 1.0, "accel_m_s2": [0.0], "status": "rule"})
        continue
    if MODE == "chatty":
        sys.stderr.write("x" * (1 << 20) + "\n")
        sys.stderr.flush()
    if c == AT:
        if MODE == "crash":
            print(f"crashing at cycle {c}", file=sys.stderr, flush=True)
            sys.exit(3)
        if MODE == "hang":
            time.sleep(3600)
        if MODE == "garbage":
            sys.stdout.write("this is not json\n")
            sys.stdout.flush()
            continue
        if MODE == "early-exit":
            sys.exit(0)
        if MODE == "error":
            send({"type": "error", "message": "solver license expired"})
            continue
        if MODE == "wrong-cycle":
            msg = dict(msg, cycle=c + 7)
        if MODE == "bad-plan":
            send(dict(gap_plan(msg, spacing), gear=[9]))
            continue
    if MODE == "late" and c == AT and not late_done:
        late_done = True
        time.sleep(2.0 * msg["time_limit_s"])
    send(gap_plan(msg, spacing))
