"""Parameters of a ship-in-ice case: its DEM/in.liggghts 'variable NAME index VALUE'
lines, overridden by NAME VALUE pairs (as liggghts -var overrides index variables)."""
import os
import re

KNOT = 1852.0 / 3600.0


def read_params(dem_dir, overrides=()):
    params = {}
    with open(os.path.join(dem_dir, "in.liggghts")) as f:
        for line in f:
            m = re.match(r"\s*variable\s+(\w+)\s+index\s+(\S+)", line)
            if m:
                params[m.group(1)] = m.group(2)
    params.update(dict(overrides))
    return params


def number(params, name):
    try:
        return float(params[name])
    except (KeyError, ValueError):
        raise SystemExit("case parameter '%s' is missing or not a number (got %r)" % (name, params.get(name)))
