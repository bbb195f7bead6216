"""Tests of the Python side of the external-controller protocol.

    python3 -m unittest discover python/tests

Standard library only (the schema tests run when jsonschema is installed).
"""

import json
import os
import subprocess
import sys
import tempfile
import textwrap
import unittest
from pathlib import Path

PY = Path(__file__).resolve().parents[1]
ROOT = PY.parent
sys.path.insert(0, str(PY))

import ecoshift  # noqa: E402
from ecoshift import instances  # noqa: E402
from ecoshift import protocol as P  # noqa: E402

try:
    import jsonschema
except ImportError:  # pragma: no cover
    jsonschema = None

HELLO = instances.hello_for("single-speed", settings={"k": 0.3, "nested": {"a": [1, 2]}}, root=ROOT)
INSTANCES = instances.load_dir(ROOT / "benches" / "instances")


def roundtrip(msg):
    line = P.dumps(msg)
    assert "\n" not in line
    return P.parse_message(line)


class RoundTrip(unittest.TestCase):
    def test_hello(self):
        back = roundtrip(HELLO)
        self.assertEqual(back, HELLO)
        self.assertEqual(back.settings["nested"]["a"], [1, 2])
        self.assertEqual(back.vehicle.config.transmission.ratios, [23.6])

    def test_hello_without_budget(self):
        # The harness's hello may leave budget_s out; each cycle's time_limit_s is the budget.
        d = json.loads(P.dumps(HELLO))
        del d["budget_s"]
        h = P.from_dict(d)
        self.assertIsNone(h.budget_s)
        self.assertNotIn("budget_s", json.loads(P.dumps(h)))

    def test_cycle_from_every_instance(self):
        self.assertGreater(len(INSTANCES), 10)
        for inst in INSTANCES:
            self.assertEqual(roundtrip(inst.cycle), inst.cycle, inst.id)

    def test_plan_ready_error_end(self):
        full = P.Plan(
            cycle=7,
            dt_s=0.2,
            accel_m_s2=[0.5, -1.25],
            gear=[0, 1],
            friction_brake_n=[0.0, 100.0],
            status="not-converged",
            stats=P.SolveStats(objective=-3.5, iterations=12, nodes=1, relaxations=2, mip_gap=0.01, extra={"x": 1.5}),
        )
        minimal = P.Plan(cycle=0, dt_s=1.0, accel_m_s2=[0.1], status="rule")
        for m in (full, minimal, P.Ready(name="n", version="1.2"), P.Error(message="boom ü"), P.End()):
            self.assertEqual(roundtrip(m), m)
        d = json.loads(P.dumps(minimal))
        self.assertNotIn("gear", d)  # optional fields left out, not null
        self.assertNotIn("stats", d)

    def test_wire_names(self):
        d = json.loads(P.dumps(INSTANCES[0].cycle))
        self.assertEqual(set(d), {"type", "cycle", "ego", "lead", "signals", "time_limit_s"})
        self.assertEqual(set(d["ego"]), {"time_s", "pos_m", "speed_m_s", "accel_m_s2", "soc", "gear"})
        self.assertEqual(set(d["lead"]), {"t0_s", "dt_s", "pos_m", "speed_m_s", "sigma_pos_m", "source"})

    def test_phase_names(self):
        red = [i for i in INSTANCES if any(s.phase == "red" for s in i.cycle.signals)]
        self.assertTrue(red, "an instance with a red signal")
        s = P.SignalObs.from_dict({"id": "a", "pos_m": 1.0, "phase": "Yellow", "time_to_change_s": None})
        self.assertEqual(s.phase, "yellow")
        self.assertEqual(s.to_dict()["phase"], "Yellow")  # as the harness writes it (Rust Phase)
        self.assertEqual(P.SignalObs.from_dict({"id": "a", "pos_m": 1, "phase": "red"}).phase, "red")
        with self.assertRaises(P.ProtocolError):
            P.SignalObs.from_dict({"id": "a", "pos_m": 1, "phase": "blue"})

    def test_non_finite_and_bad_lines(self):
        # serde_json writes NaN as null: it reads back as NaN.
        c = json.loads(P.dumps(INSTANCES[0].cycle))
        c["lead"]["sigma_pos_m"][1] = None
        back = P.from_dict(c)
        self.assertNotEqual(back.lead.sigma_pos_m[1], back.lead.sigma_pos_m[1])
        p = P.Plan(cycle=1, dt_s=0.2, accel_m_s2=[float("nan")], status="optimal")
        self.assertIsNone(json.loads(P.dumps(p))["accel_m_s2"][0])  # valid JSON, never NaN
        for bad in ("{", "[]", '{"type":"nope"}', '{"type":"plan","cycle":0}', '{"type":"plan","cycle":0,"dt_s":1,"accel_m_s2":[],"status":"great"}'):
            with self.assertRaises(P.ProtocolError, msg=bad):
                P.parse_message(bad)

    def test_lead_at_interpolates_and_clamps(self):
        lead = P.LeadPrediction(t0_s=10.0, dt_s=0.5, pos_m=[0.0, 1.0, 3.0], speed_m_s=[2.0, 4.0, 4.0], sigma_pos_m=[0, 0, 1])
        self.assertEqual(lead.at(10.25), (0.5, 3.0, 0.0))
        self.assertEqual(lead.at(9.0), (0.0, 2.0, 0.0))
        self.assertEqual(lead.at(20.0), (3.0, 4.0, 1.0))

    def test_offline_vehicle_matches_the_harness_fit(self):
        # `ecoshift fit-power --vehicle single-speed` prints these (4 decimals).
        pf = HELLO.vehicle.power_fit
        for got, want in ((pf.p00, -942.8424), (pf.p10, 1.8364), (pf.p01, 28.1960), (pf.p11, 1.0052)):
            self.assertAlmostEqual(got, want, places=3)
        self.assertEqual(pf.n_points, 1681)
        self.assertAlmostEqual(HELLO.vehicle.envelope.t_max(0.0), 309.75)
        self.assertEqual(HELLO.vehicle.envelope.t_max(2000.0), 0.0)


@unittest.skipIf(jsonschema is None, "jsonschema not installed")
class Schema(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        schema = json.loads((ROOT / "docs" / "protocol.schema.json").read_text())
        jsonschema.Draft202012Validator.check_schema(schema)
        cls.v = jsonschema.Draft202012Validator(schema)
        cls.schema = schema

    def test_defs_per_message(self):
        for t in ("hello", "ready", "cycle", "plan", "error", "end"):
            self.assertIn(t, self.schema["$defs"])

    def test_our_messages_validate(self):
        msgs = [HELLO, P.Ready(name="x", version="0"), P.End(), P.Error(message="m")]
        msgs += [i.cycle for i in INSTANCES]
        msgs.append(P.Plan(cycle=2, dt_s=0.2, accel_m_s2=[1.0], gear=[0], friction_brake_n=[0.0], status="optimal",
                           stats=P.SolveStats(objective=None, iterations=3, extra={"a": 1.0})))
        for m in msgs:
            errs = list(self.v.iter_errors(json.loads(P.dumps(m))))
            self.assertEqual(errs, [], f"{type(m).__name__}: {errs[:1]}")

    def test_schema_rejects(self):
        bad = [
            {"type": "plan", "cycle": 0, "dt_s": 1, "accel_m_s2": [0], "status": "great"},
            {"type": "plan", "cycle": -1, "dt_s": 1, "accel_m_s2": [0], "status": "rule"},
            {"type": "ready", "protocol": 2, "name": "a", "version": "1"},
            {"type": "end", "extra": 1},
            {"type": "bogus"},
        ]
        for b in bad:
            self.assertFalse(self.v.is_valid(b), b)

    def test_validate_transcript_tool(self):
        tool = PY / "tools" / "validate_transcript.py"
        with tempfile.TemporaryDirectory() as d:
            good = Path(d) / "good.jsonl"
            lines = [
                {"dir": "to-controller", "msg": json.loads(P.dumps(HELLO))},
                {"dir": "from-controller", "msg": {"type": "ready", "protocol": 1, "name": "a", "version": "1"}},
                {"dir": "to-controller", "msg": json.loads(P.dumps(INSTANCES[0].cycle))},
                {"dir": "from-controller", "msg": {"type": "plan", "cycle": 0, "dt_s": 1.0, "accel_m_s2": [0.0], "status": "rule"}},
                {"dir": "to-controller", "msg": {"type": "end"}},
            ]
            good.write_text("".join(json.dumps(x) + "\n" for x in lines))
            r = subprocess.run([sys.executable, str(tool), str(good)], capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            bad = Path(d) / "bad.jsonl"
            lines[3]["msg"]["accel_m_s2"] = ["x"]
            lines[4]["dir"] = "from-controller"
            bad.write_text("".join(json.dumps(x) + "\n" for x in lines) + "not json\n")
            r = subprocess.run([sys.executable, str(tool), str(good), str(bad)], capture_output=True, text=True)
            self.assertEqual(r.returncode, 1)
            self.assertIn("bad.jsonl:4: plan: msg/accel_m_s2/0", r.stdout)
            self.assertIn("bad.jsonl:5: a `end` message cannot go from-controller", r.stdout)
            self.assertIn("bad.jsonl:6: not JSON", r.stdout)


CONTROLLER = textwrap.dedent(
    """
    import os, sys
    import ecoshift

    def plan(hello, cycle):
        print("a user print")                  # must not reach the protocol stream
        os.write(1, b"a C library on fd 1\\n")  # nor this (IPOPT's banner, say)
        if cycle.cycle == int(os.environ.get("FAIL_AT", "-1")):
            raise RuntimeError("deliberate failure")
        gap = cycle.lead.pos_m[0] - cycle.ego.pos_m
        return ecoshift.Plan(dt_s=1.0, accel_m_s2=[0.01 * gap], status="rule",
                             stats=ecoshift.SolveStats(extra={"k": hello.settings.get("k", 0)}))

    class Obj:
        def start(self, hello):
            self.k = hello.settings["k"]
        def plan(self, cycle):
            return ecoshift.Plan(dt_s=0.2, accel_m_s2=[self.k] * 3, status="optimal")

    ecoshift.serve(Obj() if os.environ.get("OBJ") else plan, name="fake", version="9")
    """
)


class FakeHarness(unittest.TestCase):
    def run_controller(self, messages, env=None):
        with tempfile.TemporaryDirectory() as d:
            script = Path(d) / "ctl.py"
            script.write_text(CONTROLLER)
            e = dict(os.environ, PYTHONPATH=str(PY), **(env or {}))
            p = subprocess.Popen([sys.executable, str(script)], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                 stderr=subprocess.PIPE, env=e)
            out = []
            # A real harness waits for each reply before the next message.
            for m in messages:
                if p.poll() is not None:
                    break
                try:
                    p.stdin.write((P.dumps(m) + "\n").encode())
                    p.stdin.flush()
                except BrokenPipeError:
                    break
                if isinstance(m, P.End):
                    break
                line = p.stdout.readline()
                if not line:
                    break
                out.append(line.decode())
            try:
                p.stdin.close()
            except BrokenPipeError:
                pass
            rest = p.stdout.read().decode()
            err = p.stderr.read().decode()
            p.stdout.close()
            p.stderr.close()
            code = p.wait(timeout=20)
            return code, out, rest, err

    def cycles(self, n):
        return [P.Cycle(cycle=k, ego=i.cycle.ego, lead=i.cycle.lead, signals=i.cycle.signals, time_limit_s=1.0)
                for k, i in enumerate(INSTANCES[:n])]

    def test_hello_cycles_end(self):
        code, out, rest, err = self.run_controller([HELLO, *self.cycles(3), P.End()])
        self.assertEqual(code, 0, err)
        self.assertEqual(rest, "")
        msgs = [P.parse_message(x) for x in out]
        self.assertEqual(msgs[0], P.Ready(name="fake", version="9"))
        self.assertEqual([m.cycle for m in msgs[1:]], [0, 1, 2])
        self.assertTrue(all(isinstance(m, P.Plan) and m.status == "rule" for m in msgs[1:]))
        self.assertEqual(msgs[1].stats.extra, {"k": 0.3})
        self.assertIn("a user print", err)
        self.assertIn("a C library on fd 1", err)
        self.assertTrue(all(x.endswith("\n") and x.count("\n") == 1 for x in out))

    def test_object_controller(self):
        code, out, _, err = self.run_controller([HELLO, *self.cycles(2), P.End()], env={"OBJ": "1"})
        self.assertEqual(code, 0, err)
        plans = [P.parse_message(x) for x in out[1:]]
        self.assertEqual([p.accel_m_s2 for p in plans], [[0.3] * 3] * 2)

    def test_exception_becomes_error(self):
        code, out, rest, err = self.run_controller([HELLO, *self.cycles(3), P.End()], env={"FAIL_AT": "1"})
        self.assertEqual(code, 1)
        msgs = [P.parse_message(x) for x in out + rest.splitlines()]
        self.assertIsInstance(msgs[1], P.Plan)
        self.assertIsInstance(msgs[-1], P.Error)
        self.assertIn("deliberate failure", msgs[-1].message)
        self.assertIn("cycle 1", msgs[-1].message)
        self.assertIn("Traceback", err)
        self.assertIn("RuntimeError: deliberate failure", err)

    def test_other_protocol_version(self):
        h = P.Hello(vehicle=HELLO.vehicle, grid=HELLO.grid, budget_s=1.0, protocol=2)
        code, out, _, _ = self.run_controller([h])
        self.assertEqual(code, 1)
        self.assertIsInstance(P.parse_message(out[0]), P.Error)

    def test_garbage_line(self):
        code, out, _, _ = self.run_controller([HELLO, {"type": "cycle", "cycle": "zero"}])
        self.assertEqual(code, 1)
        self.assertIsInstance(P.parse_message(out[-1]), P.Error)

    def test_in_process_run(self):
        import io

        lines = "".join(P.dumps(m) + "\n" for m in [HELLO, *self.cycles(2), P.End()]).encode()
        out, err = io.StringIO(), io.StringIO()
        code = ecoshift.serve.__globals__["run"](
            lambda h, c: P.Plan(dt_s=1.0, accel_m_s2=[float("nan")], status="rule"), io.BytesIO(lines), out, err)
        self.assertEqual(code, 0)
        plans = [P.parse_message(x) for x in out.getvalue().splitlines()[1:]]
        # A non-finite plan goes out empty (the harness's fallback), valid JSON.
        self.assertEqual([p.accel_m_s2 for p in plans], [[], []])
        self.assertIn("non-finite", err.getvalue())


if __name__ == "__main__":
    unittest.main()
