// Phase densities on faces used by VoF/alphaEqn.H (constant here).
const dimensionedScalar& rho1f(rho1);
const dimensionedScalar& rho2f(rho2);
