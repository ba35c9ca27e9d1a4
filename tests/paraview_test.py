"""ParaView's readers on a run of tests/data/paraview_run.toml (run by tests/paraview_test.sh).

  paraview_test.py RUN                        the reader checks
  paraview_test.py --check-screenshot PNG     the screenshot shows something

The Xdmf3 reader must give, at every time step, what the HDF5 files hold: the snapshot times,
one point per particle with the solver's arrays and values, and the pusher wall's square where
its motion puts it (x = -8 mm + 0.1 m/s * t). Exits non-zero with the first failure.
"""

import os
import sys

import h5py
import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy

PUSHER_X0, PUSHER_SPEED = -0.008, 0.1  # tests/data/paraview_run.toml
ARRAYS = ["radius", "velocity", "angular_velocity", "speed", "contact_force", "coordination",
          "id", "material"]


def fail(message):
    print(f"paraview_test: FAIL: {message}", file=sys.stderr)
    sys.exit(1)


def block_arrays(dataset):
    pd = dataset.GetPointData()
    return {pd.GetArrayName(k): vtk_to_numpy(pd.GetArray(k)) for k in range(pd.GetNumberOfArrays())}


def check_reader(run):
    import paraview.simple as pv
    from paraview import servermanager
    from sdfdem.paraview_view import open_run, xdmf_times

    rv = open_run(run)  # the module the script uses: absolute path, block selectors
    with h5py.File(os.path.join(run, "snapshots.h5")) as index:
        times = index["time"][...]
        counts = index["particle_count"][...]
    if len(rv.times) != len(times) or not np.allclose(rv.times, times, rtol=0, atol=1e-15):
        fail(f"time steps {rv.times}, snapshots.h5 has {list(times)}")
    if not np.array_equal(xdmf_times(rv.xdmf), times):
        fail(f"the XDMF's times {xdmf_times(rv.xdmf)} differ from snapshots.h5's")
    if rv.wall_names != ["floor", "pusher"]:
        fail(f"walls {rv.wall_names}, the scenario has floor and pusher")
    pusher = pv.MergeBlocks(Input=pv.ExtractBlock(
        Input=rv.reader, Selectors=["//*[@label='pusher' or starts-with(@label, 'pusher[')]"]))
    for k, t in enumerate(times):
        rv.particles.UpdatePipeline(t)
        particles = servermanager.Fetch(rv.particles)
        if particles.GetNumberOfPoints() != counts[k] or particles.GetNumberOfCells() != counts[k]:
            fail(f"t = {t}: {particles.GetNumberOfPoints()} points, "
                 f"{particles.GetNumberOfCells()} cells; the snapshot has {counts[k]} particles")
        arrays = block_arrays(particles)
        missing = [a for a in ARRAYS if a not in arrays]
        if missing:
            fail(f"t = {t}: arrays {missing} are missing from {sorted(arrays)}")
        with h5py.File(os.path.join(run, "snapshots", f"{k:06d}.h5")) as snap:
            points = vtk_to_numpy(particles.GetPoints().GetData())
            for name, got, want in [("position", points, snap["position"][...]),
                                    ("velocity", arrays["velocity"], snap["velocity"][...]),
                                    ("radius", arrays["radius"], snap["radius"][...]),
                                    ("id", arrays["id"], snap["id"][...].astype(np.int64))]:
                if got.shape != want.shape or not np.array_equal(got, want):
                    fail(f"t = {t}: '{name}' read by ParaView differs from the snapshot's")
        pusher.UpdatePipeline(t)
        x_min, x_max = servermanager.Fetch(pusher).GetBounds()[0:2]
        expected = PUSHER_X0 + PUSHER_SPEED * t
        if abs(x_min - expected) > 1e-7 or abs(x_max - expected) > 1e-7:
            fail(f"t = {t}: the pusher is drawn at x in [{x_min}, {x_max}], its motion puts it "
                 f"at {expected}")
    if len(times) < 3 or abs(PUSHER_SPEED * (times[-1] - times[1])) < 1e-3:
        fail("the run has too few snapshots for the moving-wall check")
    print(f"paraview_test: {len(times)} time steps, {counts[-1]} particles, arrays and the "
          "moving wall as the files hold them")


def check_screenshot(path):
    from vtkmodules.vtkIOImage import vtkPNGReader

    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    w, h, _ = image.GetDimensions()
    if (w, h) != (640, 360):
        fail(f"{path}: {w} x {h} pixels, asked for 640 x 360")
    pixels = vtk_to_numpy(image.GetPointData().GetScalars())[:, :3].astype(int).reshape(h, w, 3)
    background = pixels[0, 0]
    drawn = np.any(pixels != background, axis=2).mean()
    # The particles are coloured by speed with viridis (purple, teal, yellow: saturated
    # colours); the background, the walls' grey and the white text are not. The colour bar
    # is, so the right fifth of the picture, where it stands, is left out.
    left = pixels[:, : 4 * w // 5]
    coloured = ((left.max(axis=2) - left.min(axis=2)) > 60).mean()
    if drawn < 0.02 or coloured < 0.005:  # drawn walls only: 0.04 %; the particles: 4 %
        fail(f"{path}: {100 * drawn:.2f} % of the pixels differ from the background, "
             f"{100 * coloured:.3f} % are particle-coloured: the picture is empty")
    print(f"paraview_test: screenshot {w} x {h}, {100 * drawn:.1f} % drawn, "
          f"{100 * coloured:.2f} % particles")


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--check-screenshot":
        check_screenshot(sys.argv[2])
    elif len(sys.argv) == 2:
        check_reader(sys.argv[1])
    else:
        fail("usage: paraview_test.py RUN | --check-screenshot PNG")
