"""The CasADi NMPC example against the Rust nmpc's NLP (skipped without casadi).

Reference objectives: the Rust IPOPT solve of the same fixed-ratio NLP on the
recorded cycle, single-speed, cold start, cutoff set fixed at the start point
(`nmpc_ipopt_compare benches/instances`, column `ipopt obj`, at fe27ae8).
"""

import math
import sys
import unittest
from pathlib import Path

PY = Path(__file__).resolve().parents[1]
ROOT = PY.parent
sys.path.insert(0, str(PY))
sys.path.insert(0, str(PY / "examples"))

import os

try:
    import casadi  # noqa: F401
    import numpy  # noqa: F401
except ImportError:  # pragma: no cover
    # CI sets ECOSHIFT_REQUIRE_CASADI=1 (.ci/checks/python.sh): there a missing
    # casadi is a failure, not a skip.
    if os.environ.get("ECOSHIFT_REQUIRE_CASADI") == "1":
        raise
    casadi = None

REFERENCE = {
    "cycles-hwfet-c0000": 4.37099718,  # stop, all 50 steps under the cutoff
    "paper-sumo-run-01-c0085": -28.85617484,  # red-light approach
    "paper-sumo-run-04-c0100": 512.24823975,  # following
    "cycles-hwfet-c0752": 11892.11001731,  # cruise
}


@unittest.skipIf(casadi is None, "casadi/numpy not installed (pip install './python[examples]')")
class CasadiNmpc(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        import casadi_nmpc
        from ecoshift import instances

        cls.M = casadi_nmpc
        cls.ctl = casadi_nmpc.CasadiNmpc()
        cls.ctl.start(instances.hello_for("single-speed", root=ROOT))
        cls.inst = {i.id: i for i in instances.load_dir(ROOT / "benches" / "instances")}

    def test_objectives_match_the_rust_nlp(self):
        for iid, want in REFERENCE.items():
            plan = self.ctl.plan(self.inst[iid].cycle, cold=True, cutoff_passes=1)
            self.assertEqual(plan.status, "optimal", iid)
            got = plan.stats.objective
            self.assertLess(abs(got - want) / max(1.0, abs(want)), 1e-5, f"{iid}: {got} vs {want}")
            self.assertEqual(len(plan.accel_m_s2), 50)
            self.assertTrue(all(math.isfinite(a) for a in plan.accel_m_s2))

    def test_reach_relaxes_the_jerk_link_at_standstill(self):
        # mpc/reach.rs test: v0 = 0, a = -2.5 -> a_prev -0.6, v_lb all 0.
        a_prev, relaxed, v_lb, v_ub = self.M.reach(0.0, -2.5, 32.0, -3.0, 2.0, -3.0, 3.0, 0.2, 50)
        self.assertTrue(relaxed)
        self.assertAlmostEqual(a_prev, -0.6, places=9)
        self.assertTrue(all(v == 0.0 for v in v_lb))
        self.assertTrue(15.0 < v_ub[50] < 20.0)

    def test_warm_started_plan_and_fallback(self):
        c = self.inst["paper-sumo-run-01-c0049"].cycle
        self.ctl.plan(c)
        plan = self.ctl.plan(c)  # warm (shift 0)
        self.assertEqual(plan.status, "optimal")
        bad = self.M.Cycle(cycle=0, ego=c.ego, lead=self.M.ecoshift.LeadPrediction(
            t0_s=c.lead.t0_s, dt_s=0.2, pos_m=[float("nan")] * 3, speed_m_s=[1.0] * 3, sigma_pos_m=[0.0] * 3))
        fb = self.ctl.plan(bad)
        self.assertEqual(fb.status, "fallback")
        self.assertEqual(fb.stats.extra.get("bad_input"), 1.0)


if __name__ == "__main__":
    unittest.main()
