"""The hull in calm water with OpenFOAM: meshing, pinning the waterline, running both modes, the water resistance."""
