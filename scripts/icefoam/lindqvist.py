"""Lindqvist (1989) level-ice resistance: the empirical rung of the fidelity ladder.

G. Lindqvist, "A straightforward method for calculation of ice resistance of ships",
POAC'89, Lulea, pp. 722-735. Angles in degrees at the interface, SI units.
"""
import math

from .materials import DEFAULT

G = DEFAULT["gravity"]


def resistance(length, breadth, draught, stem_angle, waterline_angle, thickness, speed,
               flexural_strength=0.5e6, youngs_modulus=DEFAULT["flexural_modulus"],
               poisson=DEFAULT["flexural_poisson"], rho_ice=DEFAULT["rho_ice"], rho_water=DEFAULT["rho_water"],
               friction=0.1, g=G):
    """Returns a dict of the crushing, bending and submersion parts (N, at zero speed)
    and the total at the given speed (m/s)."""
    phi = math.radians(stem_angle)
    alpha = math.radians(waterline_angle)
    psi = math.atan(math.tan(phi) / math.sin(alpha))           # normal angle
    mu, h, B, T, L = friction, thickness, breadth, draught, length
    crushing = 0.5 * flexural_strength * h**2 * (math.tan(phi) + mu * math.cos(phi) / math.cos(psi)) \
        / (1.0 - mu * math.sin(phi) / math.cos(psi))
    bending = 27.0 / 64.0 * flexural_strength * B * h**1.5 \
        / math.sqrt(youngs_modulus / (12.0 * (1.0 - poisson**2) * rho_water * g)) \
        * (math.tan(psi) + mu * math.cos(phi) / (math.sin(alpha) * math.cos(psi))) * (1.0 + 1.0 / math.cos(psi))
    K = mu * (0.7 * L - T / math.tan(phi) - B / (4.0 * math.tan(alpha))
              + T * math.cos(phi) * math.cos(psi) * math.sqrt(1.0 / math.sin(phi)**2 + 1.0 / math.tan(alpha)**2))
    submersion = (rho_water - rho_ice) * g * h * B * (T * (B + T) / (B + 2.0 * T) + K)
    total = (crushing + bending) * (1.0 + 1.4 * speed / math.sqrt(g * h)) \
        + submersion * (1.0 + 9.4 * speed / math.sqrt(g * L))
    return {"crushing": crushing, "bending": bending, "submersion": submersion, "total": total,
            "normal_angle": math.degrees(psi)}


def characteristic_length(thickness, youngs_modulus=DEFAULT["flexural_modulus"], poisson=DEFAULT["flexural_poisson"],
                          rho_water=DEFAULT["rho_water"], g=G):
    """l_c = (E h^3 / (12 (1 - nu^2) rho_w g))^(1/4) of a floating ice plate (m): the length
    over which it deflects under a load (the same E and nu as resistance())."""
    return (youngs_modulus * thickness**3 / (12.0 * (1.0 - poisson**2) * rho_water * g)) ** 0.25

