// Explicit/implicit phase-fraction sources and dilatation used by VoF/alphaEqn.H:
// none for two incompressible immiscible phases.
zeroField Su;
zeroField Sp;
zeroField divU;
