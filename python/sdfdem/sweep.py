"""A shoe-speed sweep's outputs (``sdfdem sweep ... -o DIR``): sweep.csv and each speed's run."""

from pathlib import Path

import numpy as np

from .run import load_run, read_series


class Sweep:
    """A sweep folder: per speed, in ascending order, ``shoe_speed`` (m/s), ``fill_ratio`` (δ),
    ``die_mass_kg``, ``wall_clock_s``, ``ok`` (bool) and ``law_fill_ratio`` (the fitted
    critical-velocity law at that speed, NaN without a fit); ``run(v)`` is that speed's Run."""

    def __init__(self, sweep_dir):
        self.dir = Path(sweep_dir)
        table = read_series(self.dir / "sweep.csv")
        self.shoe_speed = table["shoe_speed_m_s"]
        self.fill_ratio = table["fill_ratio"]
        self.die_mass_kg = table["die_mass_kg"]
        self.wall_clock_s = table["wall_clock_s"]
        self.ok = table["ok"] != 0
        self.law_fill_ratio = table["law_fill_ratio"]

    def fit(self):
        """(v_c, n) of the law δ = (v_c / v)^n that sweep.csv's law_fill_ratio holds, from its
        values at the two fastest speeds above v_c; None without a fit."""
        above = np.flatnonzero(np.isfinite(self.law_fill_ratio) & (self.law_fill_ratio < 1.0))
        if len(above) < 2:
            return None
        a, b = above[-2], above[-1]
        n = -np.log(self.law_fill_ratio[b] / self.law_fill_ratio[a]) / np.log(
            self.shoe_speed[b] / self.shoe_speed[a])
        vc = self.shoe_speed[b] * self.law_fill_ratio[b] ** (1.0 / n)
        return float(vc), float(n)

    def run(self, speed):
        """The run at shoe speed `speed` (m/s; one of shoe_speed)."""
        return load_run(self.dir / f"v_{speed:g}")


def load_sweep(sweep_dir):
    """The sweep in folder sweep_dir.

    @param sweep_dir  the folder
    @return           a Sweep
    """
    return Sweep(sweep_dir)
