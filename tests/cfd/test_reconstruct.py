#!/usr/bin/python3
"""Cell velocity reconstructed from face fluxes (iceInterFoam's reconstructFlux).

The pressure corrector sets U = HbyA + rAU reconstruct(flux). For the flux of a
uniform velocity, phi_f = S_f . U0, the reconstruction returns U0 in every cell
exactly (sum_f n_f S_f^T U0 = sum_f n_f phi_f), on any mesh. Checked on
  1. a skewed, graded 3-D hex block (non-orthogonal cells, like the snapped cells
     next to the hull), and the same mesh renumbered (renumberMesh): the result
     must not depend on the cell order;
  2. the 2-D damBreakTiny mesh (an empty direction, whose component stays 0).
Tolerance: 1e-12 relative (round-off of a 3x3 inverse). fvc::reconstruct's error on
the same meshes is printed: in Debian's v1912 build it was 0.125 on the skewed block
(cfd_solver/iceInterFoam/reconstructFlux.H).

Usage: test_reconstruct.py <ICEFOAM_SOURCE_DIR> <CMAKE_BINARY_DIR>
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

from icefoam import testing

TOL = 1e-12

SKEWED_BLOCK = """FoamFile { version 2.0; format ascii; class dictionary; object blockMeshDict; }
scale 1;
vertices ((0 0 0) (4 0 0) (5 3 0) (1 3.5 0) (0.5 0.3 2) (4.2 0.5 2.5) (5.5 3.2 2.2) (1.2 3.8 2.4));
blocks (hex (0 1 2 3 4 5 6 7) (6 5 4) simpleGrading (2 0.5 1.5));
boundary ();
defaultPatch { name walls; type wall; }
"""
CONTROL = """FoamFile { version 2.0; format ascii; class dictionary; object controlDict; }
application reconstructCheck; startFrom startTime; startTime 0; stopAt endTime; endTime 0;
deltaT 1; writeControl timeStep; writeInterval 1;
"""
SCHEMES = """FoamFile { version 2.0; format ascii; class dictionary; object fvSchemes; }
ddtSchemes { default Euler; } gradSchemes { default Gauss linear; } divSchemes { default none; }
laplacianSchemes { default Gauss linear corrected; } interpolationSchemes { default linear; }
snGradSchemes { default corrected; }
"""
SOLUTION = """FoamFile { version 2.0; format ascii; class dictionary; object fvSolution; }
"""


def sh(cmd, cwd, env):
    full = '. "$ICEFOAM_ROOT/scripts/openfoam_env.sh" && ' + cmd
    r = subprocess.run(["bash", "-c", full], cwd=cwd, env=env, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"'{cmd}' failed in {cwd} (rc {r.returncode}):\n{(r.stdout + r.stderr)[-3000:]}")
    return r.stdout


def errors(case, env):
    out = sh("reconstructCheck", case, env)
    own = float(re.search(r"reconstructFlux max relative error (\S+)", out).group(1))
    lib = float(re.search(r"fvc::reconstruct max relative error (\S+)", out).group(1))
    cells = int(re.search(r"cells (\d+)", out).group(1))
    return cells, own, lib


def make_case(path, block_mesh_dict, env):
    os.makedirs(os.path.join(path, "system"))
    os.makedirs(os.path.join(path, "constant"))
    for name, text in (("blockMeshDict", block_mesh_dict), ("controlDict", CONTROL),
                       ("fvSchemes", SCHEMES), ("fvSolution", SOLUTION)):
        with open(os.path.join(path, "system", name), "w") as f:
            f.write(text)
    sh("blockMesh", path, env)


def main():
    src = os.path.abspath(sys.argv[1])
    env = dict(os.environ, ICEFOAM_ROOT=src)
    tmp = tempfile.mkdtemp(prefix="reconstruct_")
    try:
        skewed = os.path.join(tmp, "skewed")
        make_case(skewed, SKEWED_BLOCK, env)
        results = [("skewed 3-D block", *errors(skewed, env))]
        sh("renumberMesh -overwrite", skewed, env)
        results.append(("skewed 3-D block, renumbered", *errors(skewed, env)))

        flat = os.path.join(tmp, "damBreakTiny")
        os.makedirs(flat)
        with open(os.path.join(src, "tests/cfd/damBreakTiny/system/blockMeshDict")) as f:
            make_case(flat, f.read(), env)
        results.append(("2-D damBreakTiny (empty z)", *errors(flat, env)))

        for name, cells, own, lib in results:
            testing.check(own < TOL, f"{name}: {cells} cells, reconstructFlux error {own:.2e} < {TOL:g} "
                          f"(fvc::reconstruct {lib:.2e}; relative, max)")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    testing.finish()


if __name__ == "__main__":
    main()
