#!/usr/bin/env bash
# The Python package (python/sdfdem) on results the solver writes here: a four-speed sweep of a
# small coarse-grained die fill (the coarse-grain validation's die at λ = 3, about a minute on
# two cores), read by python_results_test.py, which checks the package's values against the
# files' own and the runs' summaries. Skipped (77) without Debian's python3 with numpy, h5py
# and matplotlib.
# Usage: python_results_test.sh SOURCE_DIR BIN_DIR PYTHON
set -euo pipefail
src=$1 bin=$2 python=$3
"$python" -c "import numpy, h5py, matplotlib" 2>/dev/null ||
  { echo "python_results_test: $python has no numpy, h5py or matplotlib"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for part in die_cylinder_6mm shoe_24mm; do
  "$bin/mesh2sdf" "$src/geometries/validation/$part.stl" -o "$tmp/$part.vdb" --voxel 0.1mm \
    --band 1.5mm --unit mm --name "$part" --quiet
done
sed -e "s|^coarse_grain = 1|coarse_grain = 3|" -e "s|GRIDS/|$tmp/|" \
  "$src/bench/coarse_grain/diefill.toml" > "$tmp/fill.toml"
"$bin/sdfdem" sweep "$tmp/fill.toml" --shoe-speed 0.4,0.1,0.2,0.8 -q -o "$tmp/sweep" > "$tmp/sweep.log"
PYTHONPATH="$src/python" "$python" "$src/tests/python_results_test.py" "$tmp/sweep"
