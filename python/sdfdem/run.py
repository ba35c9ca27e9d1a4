"""One run's outputs (docs/output.md): summary.json, series.csv, the snapshots and diefill.h5."""

import csv
import json
from pathlib import Path

import h5py
import numpy as np


def read_series(path):
    """series.csv (or any of sdfdem's CSV files) as a dict of column name -> numpy array.

    Numeric columns are float64 arrays (integer counts included); a column with text, such as
    a die fill's ``phase``, is an array of str.

    @param path  the CSV file
    @return      {column: array}, in the file's column order
    """
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise ValueError(f"{path}: empty, not an sdfdem CSV file")
    header, body = rows[0], rows[1:]
    columns = {}
    for k, name in enumerate(header):
        values = [row[k] for row in body]
        try:
            columns[name] = np.array([float(v) for v in values], dtype=np.float64)
        except ValueError:
            columns[name] = np.array(values, dtype=str)
    return columns


class Snapshot:
    """One snapshot file (snapshots/NNNNNN.h5). Each dataset is an attribute of the same name,
    read from the file when first used: ``position`` (N x 3), ``velocity``, ``angular_velocity``,
    ``radius``, ``id``, ``material``, and the others docs/output.md lists."""

    def __init__(self, path, time, step):
        self.path = Path(path)
        self.time = float(time)
        self.step = int(step)
        self._cache = {}

    def names(self):
        """The datasets and groups at the file's root."""
        with h5py.File(self.path, "r") as f:
            return list(f.keys())

    def attributes(self):
        """The root attributes: time, step and the build that wrote the file."""
        with h5py.File(self.path, "r") as f:
            return {k: _plain(v) for k, v in f.attrs.items()}

    def __getattr__(self, name):
        if name.startswith("_"):
            raise AttributeError(name)
        if name not in self._cache:
            with h5py.File(self.path, "r") as f:
                if name not in f:
                    raise AttributeError(f"{self.path} has no dataset /{name}")
                self._cache[name] = f[name][()]
        return self._cache[name]

    def __repr__(self):
        return f"Snapshot(t={self.time:g} s, step {self.step}, {self.path.name})"


class Snapshots:
    """The run's snapshots in time order, from snapshots.h5: ``time`` and ``step`` arrays,
    ``len()``, ``[k]`` (negative k from the end) and ``at(t)``, the one nearest a time."""

    def __init__(self, run_dir):
        self._dir = Path(run_dir)
        with h5py.File(self._dir / "snapshots.h5", "r") as f:
            self.time = f["time"][()]
            self.step = f["step"][()]
            self.particle_count = f["particle_count"][()]
            self.material_names = [_plain(m) for m in f["material_names"][()]]

    def __len__(self):
        return len(self.time)

    def __getitem__(self, k):
        n = len(self)
        if k < 0:
            k += n
        if not 0 <= k < n:
            raise IndexError(f"snapshot {k}: the run has {n}")
        return Snapshot(self._dir / "snapshots" / f"{k:06d}.h5", self.time[k], self.step[k])

    def __iter__(self):
        return (self[k] for k in range(len(self)))

    def at(self, t):
        """The snapshot nearest time t (s)."""
        if len(self) == 0:
            raise IndexError("the run has no snapshots")
        return self[int(np.argmin(np.abs(self.time - t)))]


class Field:
    """A binned 2-D field of diefill.h5: ``value`` (rows x columns, NaN where nothing was
    measured), the lower-left corner (``u0``, ``v0``) and the bin size (``du``, ``dv``), m;
    ``u`` and ``v`` are the bin centres along the columns and the rows."""

    def __init__(self, dataset):
        self.value = dataset[()]
        a = dataset.attrs
        self.u0, self.v0, self.du, self.dv = (float(a[k]) for k in ("u0", "v0", "du", "dv"))
        rows, cols = self.value.shape
        self.u = self.u0 + (np.arange(cols) + 0.5) * self.du
        self.v = self.v0 + (np.arange(rows) + 0.5) * self.dv

    def extent(self):
        """(left, right, bottom, top) for matplotlib's imshow(..., origin="lower")."""
        rows, cols = self.value.shape
        return (self.u0, self.u0 + cols * self.du, self.v0, self.v0 + rows * self.dv)


class DieFill:
    """diefill.h5 of a die fill: ``series`` (time, fill_ratio, die_mass, projected_area,
    shoe_x), the PIV fields by sample, the fill maps and the floor load (docs/diefill.md)."""

    def __init__(self, path):
        self.path = Path(path)
        with h5py.File(self.path, "r") as f:
            self.series = {k: f["series"][k][()] for k in f["series"]}
            self.coarse_grain = float(f.attrs["coarse_grain"])
            self.samples = len(f["piv"]) if "piv" in f else 0

    def piv(self, k):
        """Sample k's velocity field at the shoe's front wall: {"time", "u", "w", "count"},
        u and w the mean velocities along x and z relative to the shoe (Fields, m/s)."""
        if k < 0:
            k += self.samples
        with h5py.File(self.path, "r") as f:
            group = f[f"piv/{k:06d}"]
            out = {name: Field(group[name]) for name in ("u", "w", "count")}
            out["time"] = float(group.attrs["time"])
        return out

    def fill_map(self, which):
        """The packing fraction in the die at the end: "top" (columns seen from above) or
        "cut" (a cut through y = 0)."""
        with h5py.File(self.path, "r") as f:
            return Field(f[f"fill_map/{which}"])

    def floor_load(self):
        """The force per area on the die's floor at the end, Pa."""
        with h5py.File(self.path, "r") as f:
            return Field(f["floor_load"])


class Run:
    """A run folder: ``summary`` (dict), ``series`` (dict of arrays), ``snapshots``
    (Snapshots, when the run wrote any) and ``diefill`` (DieFill, for a die fill; else None)."""

    def __init__(self, run_dir):
        self.dir = Path(run_dir)
        if not (self.dir / "summary.json").exists():
            raise FileNotFoundError(f"{self.dir}: no summary.json; is this an sdfdem run folder?")
        with open(self.dir / "summary.json") as f:
            self.summary = json.load(f)
        self._series = None
        self.snapshots = Snapshots(self.dir) if (self.dir / "snapshots.h5").exists() else None
        diefill = self.dir / "diefill.h5"
        self.diefill = DieFill(diefill) if diefill.exists() else None

    @property
    def series(self):
        """series.csv as {column: array}, read when first used."""
        if self._series is None:
            self._series = read_series(self.dir / "series.csv")
        return self._series

    def __repr__(self):
        n = len(self.snapshots) if self.snapshots else 0
        return f"Run({self.dir}, {self.summary['scenario']['name']}, {n} snapshots)"


def load_run(run_dir):
    """The run in folder run_dir (what ``sdfdem run ... -o run_dir`` wrote).

    @param run_dir  the folder
    @return         a Run
    """
    return Run(run_dir)


def _plain(value):
    """An HDF5 string (bytes or numpy bytes) as str; other values as they are."""
    if isinstance(value, (bytes, np.bytes_)):
        return value.decode()
    return value
