"""sdfdem's results as numpy arrays and dicts.

A run folder (``sdfdem run ... -o DIR``) and a sweep folder (``sdfdem sweep ... -o DIR``) read
as Python objects; the HDF5 files are read with h5py when a value is asked for, so opening a
run of many snapshots costs nothing until one is used.

Example::

    import sdfdem
    run = sdfdem.load_run("out/gear")
    print(run.summary["die_fill"]["fill_ratio"])
    t, delta = run.series["time_s"], run.series["fill_ratio"]
    last = run.snapshots[-1]                   # a Snapshot; its arrays are read on access
    print(last.time, last.position.shape)
    top = run.diefill.fill_map("top")          # a Field: value, x and y of its bin centres
    sweep = sdfdem.load_sweep("out/sweep")
    print(sweep.shoe_speed, sweep.fill_ratio, sweep.law_fill_ratio)
"""

from .run import DieFill, Field, Run, Snapshot, Snapshots, load_run, read_series
from .sweep import Sweep, load_sweep

__all__ = ["DieFill", "Field", "Run", "Snapshot", "Snapshots", "Sweep", "load_run",
           "load_sweep", "read_series"]
__version__ = "0.1.0"
