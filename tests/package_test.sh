#!/usr/bin/env bash
# The Debian package as a user gets it: cpack builds the .deb from this build; it is unpacked
# with dpkg-deb -x into a temporary root (an installed sdfdem is never touched) and the unpacked
# programs run from there: --version, a shipped geometry converted from share/sdfdem/, the drop
# scenario from share/sdfdem/scenarios/, and sdfdem-workspace making a folder with a grid.
# Usage: package_test.sh BUILD_DIR VERSION
set -euo pipefail
build=$1 version=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "package_test: $*" >&2; exit 1; }

cpack --config "$build/CPackConfig.cmake" -B "$tmp/pkg" > "$tmp/cpack.log" 2>&1 ||
  { cat "$tmp/cpack.log" >&2; fail "cpack failed"; }
deb=$tmp/pkg/sdfdem_${version}_amd64.deb
[ -f "$deb" ] || fail "no $deb (cpack wrote: $(ls "$tmp/pkg"))"

# Runtime packages only: the libraries' -dev packages are for building.
depends=$(dpkg-deb -f "$deb" Depends)
echo "Depends: $depends"
case $depends in *-dev*) fail "a -dev package among the dependencies: $depends" ;; esac
for p in libopenvdb libhdf5 libtbb libassimp fonts-dejavu-core; do
  case $depends in *"$p"*) ;; *) fail "$p missing from the dependencies: $depends" ;; esac
done

dpkg-deb -x "$deb" "$tmp/root"
usr=$tmp/root/usr
for p in mesh2sdf sdfcheck sdfdem; do
  out=$("$usr/bin/$p" --version)
  [[ $out =~ ^$p\ $version\ \(commit\ ([0-9a-f]{12}(-dirty)?|unknown)\)$ ]] ||
    fail "$p --version printed '$out', not '$p $version (commit …)'"
done
for f in share/sdfdem/scenarios/diefill_gear.toml share/sdfdem/geometries/die_gear.stl \
         share/sdfdem/make-grids share/doc/sdfdem/README.md share/doc/sdfdem/scenario.md; do
  [ -f "$usr/$f" ] || fail "the package has no /usr/$f"
done

# Run from a folder of the user's, away from the source tree.
cd "$tmp"
"$usr/bin/mesh2sdf" "$usr/share/sdfdem/geometries/validation/flat_plate.stl" -o plate.vdb \
  --voxel 0.5mm --band 2mm --unit mm --quiet
[ -s plate.vdb ] || fail "mesh2sdf wrote no plate.vdb"
"$usr/bin/sdfdem" run "$usr/share/sdfdem/scenarios/validation_drop.toml" -o drop --quiet
python3 - drop/summary.json <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
assert s["final"]["particles"] == 1, s["final"]
assert abs(s["final"]["time"] - 0.05) < 1e-9, s["final"]
PY

"$usr/bin/sdfdem-workspace" ws shoe > workspace.log
[ -s ws/out/grids/shoe.vdb ] || fail "sdfdem-workspace made no ws/out/grids/shoe.vdb"
[ -f ws/scenarios/diefill_gear.toml ] || fail "sdfdem-workspace copied no scenarios"
grep -q "grids/shoe.vdb" ws/scenarios/diefill_gear.toml || fail "the copied scenario does not point at the grids"
# The Python package, from the unpacked dist-packages (when this python3 has numpy and h5py).
if /usr/bin/python3 -c "import numpy, h5py" 2>/dev/null; then
  PYTHONPATH=$usr/lib/python3/dist-packages /usr/bin/python3 -c "
import sdfdem, sys
run = sdfdem.load_run('drop')
assert sdfdem.__file__.startswith('$usr/'), sdfdem.__file__
assert run.summary['final']['particles'] == 1 and len(run.snapshots) > 1, run
assert run.snapshots[-1].position.shape == (1, 3)
" || fail "the unpacked Python package does not read the drop run"
fi
# The ParaView launcher finds the unpacked package by itself, and refuses a folder without a run.
"$usr/bin/sdfdem-paraview-view" --help | grep -q "screenshot" || fail "sdfdem-paraview-view --help"
status=0
"$usr/bin/sdfdem-paraview-view" ws --screenshot x.png 2> view.log || status=$?
[ "$status" = 2 ] && grep -q "no snapshots.xdmf" view.log ||
  fail "sdfdem-paraview-view on a folder without a run: exit $status, $(cat view.log)"
echo "package_test: $deb unpacked and run"
