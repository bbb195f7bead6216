"""Unit tests of the generator's own logic (no SUMO needed):

    python3 -m unittest discover -s scenarios/generate

The end-to-end check against SUMO is .ci/regenerate_check.sh.
"""

import gzip
import os
import sys
import tempfile
import unittest
from unittest import mock

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import noise_floor  # noqa: E402
import paper_sumo  # noqa: E402
import postprocess  # noqa: E402
import sumo_run  # noqa: E402
import th55_like  # noqa: E402
from spec import pick  # noqa: E402


class MissingSumo(unittest.TestCase):
    def test_message_says_how_to_install(self):
        with mock.patch.dict(sys.modules, {"sumo": None}), mock.patch.dict(os.environ, {}, clear=True):
            with self.assertRaises(sumo_run.SumoMissing) as e:
                sumo_run.sumo_bin("sumo")
        self.assertIn("pip install", str(e.exception))
        self.assertIn(sumo_run.PINNED, str(e.exception))


class Gzip(unittest.TestCase):
    def test_same_input_same_bytes(self):
        d = tempfile.mkdtemp()
        src = os.path.join(d, "a.xml")
        with open(src, "w") as f:
            f.write("<fcd-export/>\n" * 100)
        outs = []
        for k in range(2):
            dst = os.path.join(d, f"a{k}.gz")
            sumo_run.gzip_file(src, dst)
            with open(dst, "rb") as f:
                outs.append(f.read())
        self.assertEqual(outs[0], outs[1])
        self.assertEqual(gzip.decompress(outs[0]).decode(), "<fcd-export/>\n" * 100)


class Checks(unittest.TestCase):
    tls = {"J1": [(0.0, "GGrr"), (10.0, "yyrr"), (14.0, "rrrr"), (40.0, "GGrr")]}

    def test_red_crossing_is_found_and_yellow_allowed(self):
        # 10 m/s through the line at 100 m: "a" crosses at t = 12 s (yellow), "b" at
        # t = 20 s (red).
        ts = [0.1 * k for k in range(250)]
        on_yellow = [(t, 10.0 * (t - 2.0), 10.0) for t in ts]
        late = [(t, 10.0 * (t - 10.0), 10.0) for t in ts]
        bad = postprocess.red_crossings({"a": on_yellow, "b": late}, [100.0], self.tls, ["J1"])
        self.assertEqual([b[0] for b in bad], ["b"])

    def test_stop_held_by_red(self):
        tr = [(0.0, 0.0, 10.0), (5.0, 50.0, 10.0), (15.0, 95.0, 0.0), (41.0, 95.0, 0.0), (45.0, 120.0, 8.0)]
        self.assertEqual(postprocess.stops(tr), [(15.0, 95.0)])
        held = postprocess.red_stops(tr, [100.0], self.tls, ["J1"])
        self.assertEqual(held, [("J1", 15.0, 95.0)])
        self.assertEqual(postprocess.stop_durations(tr), [30.0])

    def test_phase_at(self):
        self.assertEqual(postprocess.phase_at(self.tls["J1"], 12.0), "y")
        self.assertEqual(postprocess.phase_at(self.tls["J1"], 20.0), "r")
        self.assertEqual(postprocess.phase_at(self.tls["J1"], 40.0), "G")


class NoiseFloor(unittest.TestCase):
    def test_prediction_times_follow_the_eval_protocol(self):
        # Every 1 s from the ego's start, while t + 10 s is within the lead's trace.
        ts = noise_floor.prediction_times(12.3, 40.0)
        self.assertEqual(ts[0], 12.3)
        self.assertEqual(ts[-1], 29.3)
        self.assertEqual(len(ts), 18)
        self.assertEqual(noise_floor.prediction_times(35.0, 40.0), [])

    def test_the_floor_is_the_pooled_variance(self):
        var = {h: [1.0, 3.0] for h in noise_floor.HORIZONS}
        bias = {h: [0.0, 0.0] for h in noise_floor.HORIZONS}
        with mock.patch.object(noise_floor.sumo_run, "sumo_version", return_value="x"):
            md = noise_floor.to_markdown("s", {"run-01": (var, bias)}, 3, 1.0)
        self.assertIn("| pooled | **1.41** |", md)


class Specs(unittest.TestCase):
    def test_paper_runs_differ_by_seed_and_connect_five_of_nine(self):
        specs = [paper_sumo.build(n) for n in paper_sumo.RUNS]
        self.assertEqual(len({s.seed for s in specs}), 10)
        self.assertEqual(len({tuple(s.connected) for s in specs}) > 1, True)
        for s in specs:
            self.assertEqual(len(s.connected), 5)
            self.assertNotIn("v10", s.connected)
            self.assertEqual([v.id for v in s.vehicles], [f"v{i}" for i in range(1, 11)])
            departs = [v.depart for v in s.vehicles]
            self.assertEqual(departs, sorted(departs))

    def test_build_is_deterministic(self):
        a, b = paper_sumo.build("run-04"), paper_sumo.build("run-04")
        self.assertEqual(a.vehicles, b.vehicles)
        self.assertEqual([p.offset for p in a.arterial.plans], [p.offset for p in b.arterial.plans])

    def test_th55_corridor_shape(self):
        s = th55_like.build("run-01")
        self.assertEqual(len(s.arterial.signal_x), 22)
        gaps = [b - a for a, b in zip([0.0] + s.arterial.signal_x, s.arterial.signal_x + [s.arterial.length_m])]
        self.assertGreater(min(gaps), 250.0)
        self.assertEqual(s.connected, ["tv1", "tv2", "tv3"])
        self.assertIn("synthetic", s.description.lower())

    def test_pick(self):
        import random

        got = pick(random.Random(1), list("abcdefghi"), 5)
        self.assertEqual(len(set(got)), 5)
        self.assertEqual(got, sorted(got))


if __name__ == "__main__":
    unittest.main()
