"""A run in ParaView: the particles as spheres coloured by speed, the walls at their pose.

Builds a ParaView pipeline on a run's ``snapshots.xdmf`` (docs/output.md) with
``paraview.simple``: run it from ``pvpython``, Debian's ``python3`` with ``python3-paraview``, or
ParaView's Python shell. ``scripts/paraview-view`` is the command-line front of this module.

ParaView 5.11's Xdmf3 readers resolve the HDF5 paths of an XDMF file opened by a relative name
wrongly (``OpenDataFile('snapshots.xdmf')`` inside the run folder looks for
``snapshots.xdmfsnapshots/000000.h5``), so the file is always opened by its absolute path.

Example (pvpython)::

    from sdfdem.paraview_view import open_run, save_screenshot
    view = open_run("out/demo/diefill_gear")      # pipeline + render view, time series ready
    save_screenshot(view, "gear.png", time=0.3)   # the snapshot at or before t = 0.3 s
"""

import os
import xml.etree.ElementTree as ElementTree
from dataclasses import dataclass
from typing import List, Optional

# Grids of a snapshot that are not walls (docs/output.md, "Index for ParaView").
_PARTICLES = "particles"
_NOT_WALLS = {_PARTICLES, "contacts", "wall_contacts"}


@dataclass
class RunView:
    """The pipeline ``open_run`` made: its reader, the particles and walls, and the view."""

    xdmf: str                      # absolute path of the run's snapshots.xdmf
    times: List[float]             # the snapshots' times, s
    wall_names: List[str]          # the walls drawn, in the file's order
    reader: object = None
    particles: object = None       # the particles' block, merged into one dataset
    walls: object = None           # the walls' blocks, merged; None without walls
    view: object = None


def xdmf_grid_names(xdmf_path: str) -> List[str]:
    """The names of the grids of the first snapshot in a run's ``snapshots.xdmf``.

    @param xdmf_path  the file
    @return           e.g. ``["particles", "table", "shoe"]``; empty for a series of none
    """
    root = ElementTree.parse(xdmf_path).getroot()
    series = root.find("./Domain/Grid")
    if series is None:
        return []
    first = series.find("Grid")
    if first is None:
        return []
    return [g.get("Name") for g in first.findall("Grid")]


def xdmf_times(xdmf_path: str) -> List[float]:
    """The snapshots' times in a run's ``snapshots.xdmf``, without ParaView.

    @param xdmf_path  the file
    @return           s, in the file's order
    """
    root = ElementTree.parse(xdmf_path).getroot()
    return [float(t.get("Value")) for t in root.findall("./Domain/Grid/Grid/Time")]


def _block_selector(names: List[str]) -> List[str]:
    # The readers label each block with its grid name plus "[k]", k the time step's index, and
    # the label changes with the time; an XPath on the label finds the block at every time.
    def quoted(text):  # an XPath 1.0 literal: either quote, whichever the name lacks
        return f'"{text}"' if "'" in text else f"'{text}'"

    return [f"//*[@label={quoted(n)} or starts-with(@label, {quoted(n + '[')})]" for n in names]


def _find_run_file(run_dir: str) -> str:
    xdmf = os.path.abspath(os.path.join(run_dir, "snapshots.xdmf"))
    if not os.path.isfile(xdmf):
        raise FileNotFoundError(
            f"{run_dir}: no snapshots.xdmf; give the folder a run wrote (sdfdem run ... -o DIR)")
    return xdmf


def open_run(run_dir: str, wall_opacity: float = 0.35, size=(1600, 900)) -> RunView:
    """Opens a run in a new render view, ready to play its snapshots.

    @param run_dir       the run's output folder (relative or absolute)
    @param wall_opacity  0 (invisible) to 1 (opaque): see-through walls show the powder in a die
    @param size          the view's size in pixels, (width, height)
    @return              the pipeline; ``RunView.view`` is the render view
    """
    import paraview.simple as pv

    xdmf = _find_run_file(run_dir)
    grids = xdmf_grid_names(xdmf)
    rv = RunView(xdmf=xdmf, times=[], wall_names=[g for g in grids if g not in _NOT_WALLS])
    rv.reader = pv.Xdmf3ReaderT(registrationName=os.path.basename(os.path.dirname(xdmf)),
                                FileName=[xdmf])
    rv.reader.UpdatePipelineInformation()
    rv.times = list(rv.reader.TimestepValues or [])
    # paraview.simple resets the camera at a view's first render, which would undo ours.
    pv._DisableFirstRenderCameraReset()
    rv.view = pv.CreateView("RenderView")
    rv.view.ViewSize = list(size)
    rv.view.OrientationAxesVisibility = 1
    rv.particles = _show_particles(pv, rv)
    rv.walls = _show_walls(pv, rv, wall_opacity) if rv.wall_names else None
    scene = pv.GetAnimationScene()
    scene.UpdateAnimationUsingDataTimeSteps()
    scene.PlayMode = "Snap To TimeSteps"
    if rv.times:
        scene.AnimationTime = rv.times[0]
    _place_camera(rv)
    return rv


def _show_particles(pv, rv: RunView):
    block = pv.ExtractBlock(registrationName="particles", Input=rv.reader,
                            Selectors=_block_selector([_PARTICLES]))
    merged = pv.MergeBlocks(registrationName="particles (merged)", Input=block)
    shown = pv.Show(merged, rv.view)
    # Spheres of the particles' own radii: Point Gaussian with the sphere shader, each point's
    # splat scaled by its "radius" (Gaussian radius 1 x radius, no scale function).
    shown.SetRepresentationType("Point Gaussian")
    shown.ShaderPreset = "Sphere"
    shown.GaussianRadius = 1.0
    shown.ScaleByArray = 1
    shown.SetScaleArray = ["POINTS", "radius"]
    shown.UseScaleFunction = 0
    pv.ColorBy(shown, ("POINTS", "speed"))
    lut = pv.GetColorTransferFunction("speed")
    lut.ApplyPreset("Viridis (matplotlib)", True)
    shown.SetScalarBarVisibility(rv.view, True)
    bar = pv.GetScalarBar(lut, rv.view)
    bar.Title = "speed"
    bar.ComponentTitle = "(m/s)"
    # One scale for the whole series, so that colours compare across frames (ParaView would
    # rescale them per frame otherwise).
    lut.AutomaticRescaleRangeMode = "Never"
    lut.RescaleTransferFunction(0.0, speed_scale(os.path.dirname(rv.xdmf)))
    pv.Hide(block, rv.view)
    return merged


def speed_scale(run_dir: str, numbers=None) -> float:
    """The top of the speed colour scale: the largest 99th percentile of the particles' speeds
    over the snapshots (read with sdfdem.Snapshots, much faster than through ParaView's reader).

    A percentile rather than the maximum, so that a few fast particles (a lost one, the last
    of a pour) do not turn the whole bed the colour of rest.

    @param run_dir  the run's folder
    @param numbers  the snapshots to look at (0, 1, ...); None: every one
    @return         m/s; 1 for a run without moving particles
    """
    import numpy as np

    from .run import Snapshots

    snapshots = Snapshots(run_dir)
    top = 0.0
    for k in range(len(snapshots)) if numbers is None else numbers:
        if snapshots.particle_count[k] > 0:
            top = max(top, float(np.percentile(snapshots[k].speed, 99)))
    return top if top > 0 else 1.0


def _show_walls(pv, rv: RunView, opacity: float):
    block = pv.ExtractBlock(registrationName="walls", Input=rv.reader,
                            Selectors=_block_selector(rv.wall_names))
    merged = pv.MergeBlocks(registrationName="walls (merged)", Input=block)
    shown = pv.Show(merged, rv.view)
    shown.SetRepresentationType("Surface")
    shown.ColorArrayName = ["POINTS", ""]  # one solid colour
    shown.AmbientColor = shown.DiffuseColor = [0.72, 0.74, 0.78]
    shown.Opacity = opacity
    pv.Hide(block, rv.view)
    return merged


def _place_camera(rv: RunView, first: int = 0):
    # Frame the powder of the first snapshot from `first` on that has any (its positions read
    # with sdfdem.Snapshots), seen from the front (−y) and 40° above, the view of a die-fill
    # experiment's camera tilted to see into the die, with a margin around it.
    import numpy as np

    from .run import Snapshots

    snapshots = Snapshots(os.path.dirname(rv.xdmf))
    box = None
    for k in range(first, len(snapshots)):
        if snapshots.particle_count[k] > 0:
            position = snapshots[k].position
            low, high = position.min(axis=0), position.max(axis=0)
            margin = 0.3 * float(np.max(high - low)) + 1e-3
            box = [v for axis in range(3) for v in (low[axis] - margin, high[axis] + margin)]
            break
    camera = rv.view.GetActiveCamera()
    camera.SetFocalPoint(0, 0, 0)
    camera.SetPosition(0, -0.75, 0.66)
    camera.SetViewUp(0, 0, 1)
    if box is None:
        rv.view.ResetCamera()
    else:
        rv.view.ResetCamera(box)
        rv.view.CenterOfRotation = [(box[2 * k] + box[2 * k + 1]) / 2 for k in range(3)]


def nearest_time(times: List[float], time: Optional[float]) -> float:
    """The snapshot time to show for a requested time: the last one at or before it.

    @param times  the series' times, increasing
    @param time   s; None: the last snapshot
    @raise ValueError  for a time before the first snapshot
    """
    if not times:
        raise ValueError("the run has no snapshots")
    if time is None:
        return times[-1]
    earlier = [t for t in times if t <= time * (1 + 1e-12) + 1e-15]
    if not earlier:
        raise ValueError(f"--time {time} is before the first snapshot, at {times[0]} s")
    return earlier[-1]


def save_screenshot(rv: RunView, path: str, time: Optional[float] = None, size=None,
                    reframe: bool = True) -> float:
    """Renders the view at a snapshot's time into a PNG.

    @param rv       from open_run
    @param path     the PNG to write
    @param time     s: the snapshot at or before it; None: the last
    @param size     (width, height) in pixels; None: the view's
    @param reframe  True: a picture of one instant, framed on its particles with its own
                    speed scale; False: the camera and scale as they are (frames of a film)
    @return         the time shown, s
    """
    import paraview.simple as pv

    shown = nearest_time(rv.times, time)
    if reframe:
        k = rv.times.index(shown)
        top = speed_scale(os.path.dirname(rv.xdmf), [k])
        pv.GetColorTransferFunction("speed").RescaleTransferFunction(0.0, top)
        _place_camera(rv, k)
    pv.GetAnimationScene().AnimationTime = shown
    rv.view.ViewTime = shown
    pv.Render(rv.view)
    pv.SaveScreenshot(path, rv.view, ImageResolution=list(size or rv.view.ViewSize))
    return shown
