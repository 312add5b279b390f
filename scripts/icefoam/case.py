"""Parameters of a case: the 'variable NAME index VALUE' lines of a LIGGGHTS input
(a case's DEM/in.liggghts, cases/common/materials.in), overridden by NAME VALUE
pairs as 'liggghts -var' overrides index variables; and the ship's kinematics."""
import os
import re

KNOT = 1852.0 / 3600.0   # m/s


def read_variables(path):
    """{NAME: VALUE string} of the file's 'variable NAME index VALUE' lines."""
    found = {}
    with open(path) as f:
        for line in f:
            m = re.match(r"\s*variable\s+(\w+)\s+index\s+(\S+)", line)
            if m:
                found[m.group(1)] = m.group(2)
    return found


def read_params(dem_dir, overrides=()):
    """The case's parameters: DEM/in.liggghts's index variables with the overrides."""
    params = read_variables(os.path.join(dem_dir, "in.liggghts"))
    params.update(dict(overrides))
    return params


def number(params, name):
    try:
        return float(params[name])
    except (KeyError, ValueError):
        raise SystemExit("case parameter '%s' is missing or not a number (got %r)" % (name, params.get(name)))


def ship_speed(params):
    """The ship's speed (m/s) from the case's speed_kn."""
    return number(params, "speed_kn") * KNOT
