#!/bin/bash
# Generates a 20 m x 20 m two-layer sheet and runs in.level_ice in ./run/
# (outputs: run/sheet.data, run/post/ice_*.vtk, run/post/fragment_sizes.txt, run/log.liggghts).
#   ./run.sh [random|hcp] [mpi ranks]       (default: random, 1 rank)
# The random sheet takes about 1-2 min to pack, the bonded run about 10 s per rank-core.
set -e
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../../.." && pwd)
packing=${1:-random}
np=${2:-1}
bin=${LIGGGHTS_ICE:-$repo/build/bin/liggghts-ice}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mkdir -p "$here/run"
cd "$here/run"
"$repo/scripts/make_level_ice" -o sheet.data --packing "$packing" --layers 2 --lx 20 --ly 20 --json sheet.json
if [ "$np" -gt 1 ]; then
  mpirun -np "$np" "$bin" -in "$here/in.level_ice" -var lx 20 -var ly 20
else
  "$bin" -in "$here/in.level_ice" -var lx 20 -var ly 20
fi
