#!/usr/bin/env bash
# The launchers in bin/ give a one-line error naming scripts/setup when the tool is
# not built (instead of a loader error), and iceInterFoam runs from a shell without
# the OpenFOAM environment. Usage: test_launchers.sh REPO_ROOT
set -u
root="$1"
fails=0
fake=$(mktemp -d)
trap 'rm -rf "$fake"' EXIT
mkdir -p "$fake/bin"
cp "$root/bin/liggghts-ice" "$root/bin/iceInterFoam" "$fake/bin/"
for tool in liggghts-ice iceInterFoam; do
    out=$("$fake/bin/$tool" -help 2>&1); rc=$?
    if [ $rc -ne 0 ] && [ "$(printf '%s\n' "$out" | wc -l)" -eq 1 ] && [[ "$out" == *"scripts/setup"* ]]; then
        echo "ok   $tool before setup: $out"
    else
        echo "FAIL $tool before setup (rc $rc): $out"; fails=$((fails + 1))
    fi
done
out=$(env -i PATH=/usr/bin:/bin HOME=/tmp "$root/bin/iceInterFoam" -help 2>&1); rc=$?
if [ $rc -eq 0 ] && [[ "$out" == *"Usage: iceInterFoam"* ]]; then
    echo "ok   iceInterFoam runs without the OpenFOAM environment loaded"
else
    echo "FAIL iceInterFoam without the OpenFOAM environment (rc $rc):"; printf '%s\n' "$out" | tail -5; fails=$((fails + 1))
fi
out=$(env -i PATH=/usr/bin:/bin HOME=/tmp "$root/bin/liggghts-ice" -help 2>&1); rc=$?
if [[ "$out" == *"bond/parallel"* ]]; then
    echo "ok   liggghts-ice launcher runs the built driver"
else
    echo "FAIL liggghts-ice launcher (rc $rc)"; fails=$((fails + 1))
fi
[ $fails -eq 0 ] && echo "all checks passed" || { echo "$fails check(s) failed"; exit 1; }
