// Make phi divergence-free after mesh motion (solves for a pressure correction).
CorrectPhi
(
    U, phi, p_rgh,
    surfaceScalarField("rAUf", fvc::interpolate(rAU())),
    geometricZeroField(),
    pimple
);

#include "continuityErrs.H"
