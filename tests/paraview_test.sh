#!/usr/bin/env bash
# ParaView's own readers on a run the solver writes here (tests/data/paraview_run.toml):
# paraview_test.py opens its snapshots.xdmf with the Xdmf3 reader and checks the time steps,
# point counts, arrays and the moving wall against the HDF5 files and the wall's motion; then
# scripts/paraview-view renders a screenshot from inside the run folder (a relative RUN), which
# must show the particles. Skipped (77) where ParaView's Python (python3-paraview) or xvfb-run
# is missing: scripts/install-deps --with-paraview installs both.
# Usage: paraview_test.sh SOURCE_DIR BIN_DIR PYTHON
set -euo pipefail
src=$1 bin=$2 python=$3
"$python" -c "import paraview.simple, h5py" 2>/dev/null ||
  { echo "paraview_test: $python has no paraview.simple (python3-paraview) or h5py; skipped"; exit 77; }
command -v xvfb-run >/dev/null ||
  { echo "paraview_test: no xvfb-run (Debian's ParaView renders through X only); skipped"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$bin/sdfdem" run "$src/tests/data/paraview_run.toml" -o "$tmp/run" -q
# -noreset: see scripts/paraview-view (Xvfb's reset drops ParaView's second connection).
PYTHONPATH="$src/python" xvfb-run -a -s "-screen 0 1280x1024x24 -noreset" \
  "$python" "$src/tests/paraview_test.py" "$tmp/run"
# The script the docs give users, with the run folder as the working directory and "." as RUN:
# the Xdmf3 readers mis-resolve a relative XDMF path, so this passes only if the script makes it
# absolute.
(cd "$tmp/run" && PATH="$(dirname "$python"):$PATH" "$src/scripts/paraview-view" . \
  --screenshot "$tmp/shot.png" --time 0.012 --size 640x360)
"$python" "$src/tests/paraview_test.py" --check-screenshot "$tmp/shot.png"
# A time before the first snapshot is refused (exit 2) before ParaView starts, and leaves no PNG.
status=0
"$src/scripts/paraview-view" "$tmp/run" --screenshot "$tmp/early.png" --time -1 2> "$tmp/early.log" ||
  status=$?
[ "$status" = 2 ] && grep -q "before the first snapshot" "$tmp/early.log" && [ ! -e "$tmp/early.png" ] ||
  { echo "paraview_test: FAIL: --time -1 gave exit $status: $(cat "$tmp/early.log")"; exit 1; }
ls -a "$tmp" | grep -q "tmp-" && { echo "paraview_test: FAIL: a temporary file was left"; exit 1; }
echo "paraview_test: passed"
