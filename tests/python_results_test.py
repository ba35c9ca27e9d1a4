"""python/sdfdem against what the solver wrote: a sweep folder (python_results_test.sh makes it).

Each value the package returns is checked against another file of the same run that holds it
(sweep.csv against the runs' summary.json, snapshots.h5 against each snapshot's attributes,
diefill.h5's series against its PIV samples), so a wrong column, index or file fails.
Usage: python_results_test.py SWEEP_DIR
"""

import json
import math
import sys
import unittest
from pathlib import Path

import h5py
import numpy as np

import sdfdem

SWEEP = Path(sys.argv.pop(1))


class SweepTest(unittest.TestCase):
    def test_the_sweep_table_is_each_runs_summary(self):
        sweep = sdfdem.load_sweep(SWEEP)
        np.testing.assert_array_equal(sweep.shoe_speed, [0.1, 0.2, 0.4, 0.8])
        self.assertTrue(sweep.ok.all())
        for v, delta, mass in zip(sweep.shoe_speed, sweep.fill_ratio, sweep.die_mass_kg):
            with open(SWEEP / f"v_{v:g}" / "summary.json") as f:
                fill = json.load(f)["die_fill"]
            self.assertEqual(delta, fill["fill_ratio"])
            self.assertEqual(mass, fill["die_mass_kg"])
            self.assertEqual(sweep.run(v).summary["die_fill"]["fill_ratio"], delta)

    def test_the_fit_reproduces_the_law_column(self):
        sweep = sdfdem.load_sweep(SWEEP)
        # δ falls with speed in this die (about 0.88, 0.85, 0.60, 0.22): the sweep has a fit. Three
        # speeds without the fastest gave a fit whose n was not significant.
        fit = sweep.fit()
        self.assertIsNotNone(fit, sweep.law_fill_ratio)
        vc, n = fit
        for v, law in zip(sweep.shoe_speed, sweep.law_fill_ratio):
            expected = 1.0 if v <= vc else (vc / v) ** n
            self.assertAlmostEqual(law, expected, delta=1e-9 * expected)


class RunTest(unittest.TestCase):
    def setUp(self):
        self.run = sdfdem.load_run(SWEEP / "v_0.2")

    def test_series_columns_are_the_csv_columns(self):
        s = self.run.series
        lines = (self.run.dir / "series.csv").read_text().splitlines()
        self.assertEqual(list(s), lines[0].split(","))
        self.assertEqual(len(s["time_s"]), len(lines) - 1)
        last = lines[-1].split(",")
        self.assertEqual(s["fill_ratio"][-1], float(last[lines[0].split(",").index("fill_ratio")]))
        self.assertTrue((np.diff(s["step"]) > 0).all())
        self.assertEqual(s["phase"].dtype.kind, "U")
        self.assertIn("stroke", set(s["phase"]))

    def test_snapshots_are_in_time_order_and_each_file_says_its_time(self):
        snaps = self.run.snapshots
        self.assertGreaterEqual(len(snaps), 2)
        for k, snap in enumerate(snaps):
            a = snap.attributes()
            self.assertEqual(a["time"], snaps.time[k])
            self.assertEqual(a["step"], snaps.step[k])
            self.assertEqual(a["sdfdem_commit"], self.run.summary["build"]["commit"])
            self.assertEqual(snap.position.shape, (snaps.particle_count[k], 3))
        last = snaps[-1]
        final = self.run.summary["final"]
        self.assertEqual(last.step, final["step"])
        self.assertEqual(len(last.radius), final["particles"])
        self.assertEqual(snaps.at(last.time + 1.0).step, last.step)
        self.assertEqual(snaps.at(-1.0).step, snaps.step[0])

    def test_the_die_fill_record(self):
        d = self.run.diefill
        self.assertIsNotNone(d)
        self.assertEqual(d.coarse_grain, 3.0)
        with h5py.File(d.path, "r") as f:
            commit = f.attrs["sdfdem_commit"]
        self.assertEqual(commit.decode() if isinstance(commit, bytes) else commit,
                         self.run.summary["build"]["commit"])
        self.assertEqual(d.samples, len(d.series["time"]))
        self.assertEqual(d.piv(-1)["time"], d.series["time"][-1])
        self.assertEqual(d.piv(0)["time"], d.series["time"][0])
        top = d.fill_map("top")
        rows, cols = top.value.shape
        self.assertEqual((len(top.v), len(top.u)), (rows, cols))
        self.assertAlmostEqual(top.u[0], top.u0 + 0.5 * top.du)
        # The die (Ø 16 mm) is under the map: its packing fraction is a real one somewhere.
        packed = top.value[np.isfinite(top.value)]
        self.assertTrue(((packed > 0.2) & (packed < 0.75)).any(), packed)
        self.assertTrue(math.isfinite(self.run.summary["die_fill"]["fill_ratio"]))


if __name__ == "__main__":
    unittest.main(verbosity=2)
