"""icefoam-dem's Python side: case parameters and materials, the hull and the ice
sheet, running LIGGGHTS and the hull CFD, the ice-resistance post-processing, the
empirical model and the test harness. The command-line tools in scripts/*.py are
thin wrappers around it; scripts/ on sys.path (a tool's own folder) makes it
importable, with no install step."""
