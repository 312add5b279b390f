#!/usr/bin/env bash
# wmake_solver.sh <solver source dir> <staging dir> [<expected binary>]
# Copies the solver's sources (changed files only, keeping wmake's timestamps
# meaningful) into a staging dir in the build tree, so wmake's objects
# (Make/<WM_OPTIONS>/) never land in the source tree, then runs wmake there.
# The binary goes to $FOAM_USER_APPBIN (build/openfoam/bin).
set -euo pipefail

src="$(cd "$1" && pwd)"
stage="$2"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"

set +u
# shellcheck source=../scripts/openfoam_env.sh
. "$here/../scripts/openfoam_env.sh"
set -u

if [ ! -x "$WM_DIR/wmake" ] || [ ! -d "$FOAM_SRC/OpenFOAM/lnInclude" ]; then
    echo "wmake_solver: OpenFOAM source/wmake not set up in $WM_PROJECT_DIR;" \
         "run scripts/fetch_openfoam_source first" >&2
    exit 1
fi

mkdir -p "$stage/Make" "$FOAM_USER_APPBIN"
for f in "$src"/*.[CH] "$src"/Make/files "$src"/Make/options; do
    rel="${f#"$src"/}"
    cmp -s "$f" "$stage/$rel" || cp "$f" "$stage/$rel"
done
# Drop staged files whose source was removed
for f in "$stage"/*.[CH]; do
    [ -e "$f" ] || continue
    [ -e "$src/${f#"$stage"/}" ] || rm -f "$f"
done

cd "$stage"
wmake -j2
exe="${3:-}"
if [ -n "$exe" ]; then
    [ -x "$exe" ] || { echo "wmake_solver: $exe was not built" >&2; exit 1; }
    touch "$exe"    # newer than its sources even when make had nothing to do
fi
