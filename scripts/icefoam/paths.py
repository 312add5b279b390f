"""Where things are in the repository and its build."""
import os

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
SCRIPTS = os.path.join(ROOT, "scripts")
CASES = os.path.join(ROOT, "cases")
COMMON_DEM = os.path.join(CASES, "common", "DEM")
COMMON_CFD = os.path.join(CASES, "common", "CFD")
MATERIALS = os.path.join(CASES, "common", "materials.in")
LIGGGHTS_ICE = os.path.join(ROOT, "bin", "liggghts-ice")
PYTHON = "/usr/bin/python3"   # Debian's, with numpy and matplotlib
OPENFOAM_ENV = os.path.join(SCRIPTS, "openfoam_env.sh")
