"""Parameters of a ship-in-ice case: the 'variable NAME index VALUE' lines of a LIGGGHTS
input (a case's DEM/in.liggghts, cases/common/materials.in), overridden by NAME VALUE
pairs as 'liggghts -var' overrides index variables; what each may be (VARIABLES, the
one list the runner checks against and the reference page is generated from); and the
ship's kinematics."""
import difflib
import os
import re

KNOT = 1852.0 / 3600.0   # m/s


class CaseError(ValueError):
    """A case that cannot run as given; the message names the parameter and what is valid."""


class Variable(object):
    """A case variable: unit, kind ('number', 'integer', 'choice', 'file', 'folder'), the valid range
    [lo, hi] (either end None: open; open_lo: lo itself is not valid), choices, and what it is."""

    def __init__(self, unit, what, kind="number", lo=None, hi=None, open_lo=False, choices=(), auto=False,
                 group="case"):
        self.unit, self.what, self.kind, self.lo, self.hi, self.open_lo = unit, what, kind, lo, hi, open_lo
        self.choices, self.auto, self.group = choices, auto, group

    def valid(self):
        """The valid values, in words."""
        if self.kind == "choice":
            return " or ".join(self.choices)
        if self.kind in ("file", "folder"):
            return "an existing " + self.kind
        lo = "" if self.lo is None else ("%s %g" % (">" if self.open_lo else ">=", self.lo))
        hi = "" if self.hi is None else "<= %g" % self.hi
        text = ("an integer " if self.kind == "integer" else "a number ") + " and ".join(p for p in (lo, hi) if p)
        return text.strip() + (", or auto" if self.auto else "")

    def parse(self, name, text):
        """The value of text, or CaseError naming name and what is valid."""
        if self.auto and text == "auto":
            return "auto"
        if self.kind == "choice":
            if text not in self.choices:
                raise CaseError("%s = %s: must be %s" % (name, text, self.valid()))
            return text
        if self.kind in ("file", "folder"):
            return text
        try:
            value = float(text)
        except ValueError:
            raise CaseError("%s = %s: not a number; must be %s (%s)" % (name, text, self.valid(), self.unit))
        if value != value or value in (float("inf"), float("-inf")):
            raise CaseError("%s = %s: must be %s (%s)" % (name, text, self.valid(), self.unit))
        if self.kind == "integer" and value != int(value):
            raise CaseError("%s = %s: must be %s" % (name, text, self.valid()))
        if (self.lo is not None and (value < self.lo or (self.open_lo and value == self.lo))) or \
                (self.hi is not None and value > self.hi):
            raise CaseError("%s = %s%s: must be %s" % (name, text, " " + self.unit if self.unit else "", self.valid()))
        return int(value) if self.kind == "integer" else value


V = Variable
# Every variable a ship case takes. 'case': a case's DEM/in.liggghts sets them; 'model':
# cases/common/DEM/in.ship_in_ice's optional ones; 'materials': cases/common/materials.in;
# 'hull': the hull, made by make_hull.py (its defaults: Ni et al. 2020, Table 1) unless
# hull_stl names a closed hull STL of one's own.
VARIABLES = {
    "speed_kn": V("kn", "ship speed", lo=0, hi=20, open_lo=True),
    "diameter": V("m", "sphere diameter", lo=0, hi=10, open_lo=True),
    "layers": V("", "particle layers of the sheet (or set ice_thickness)", "integer", 1, 10),
    "ice_thickness": V("m", "sheet thickness; sets layers (random: layers x diameter, hcp: "
                       "diameter (1 + (layers - 1) sqrt(2/3)))", lo=0, hi=20, open_lo=True),
    "packing": V("", "random (the paper's, grown in LIGGGHTS) or hcp", "choice", choices=("random", "hcp")),
    "packing_seed": V("", "seed of the random packing (ensemble members differ by it)", "integer", 1, 1e9),
    "sheet_length": V("m", "sheet length along the track; ice edge at x = 0", lo=0, hi=2000, open_lo=True),
    "sheet_width": V("m", "sheet width across the track; wider than the ship", lo=0, hi=2000, open_lo=True),
    "start_gap": V("m", "stem (at the waterline) to the ice edge at t = 0", lo=0, hi=1000),
    "run_time": V("s", "simulated time; the run must reach the ice", lo=0, hi=1e4, open_lo=True),
    "dt": V("s", "DEM time step; auto: 0.8 of the smaller of the bond limit and 0.2 Rayleigh times",
            lo=0, hi=1e-2, open_lo=True, auto=True),
    "bond_modulus": V("Pa", "Young's modulus of the bonds", lo=1e5, hi=1e12),
    "bond_strength": V("Pa", "tensile = shear strength of the bonds", lo=0, hi=1e10, open_lo=True),
    "drag": V("", "drag coefficient of a sphere in still water", lo=0, hi=10),
    "fluid_every": V("", "DEM steps per fluid-force update", "integer", 1, 10000),
    "print_every": V("s", "interval of the resistance samples", lo=0, open_lo=True),
    "output_every": V("s", "interval of VTK dumps, restart files and progress lines", lo=0, open_lo=True),
    "hull_resolution": V("m", "triangle size of the hull mesh", lo=0.05, hi=10),
    "common": V("", "the shared model's folder (Allrun passes its absolute path)", "folder"),
    "bond_damping": V("", "fraction of critical damping of each bond mode", lo=0, hi=1, group="model"),
    "bond_weibull": V("", "Weibull modulus of the bond strengths: 0 (all equal) or >= 1", lo=0, hi=100, group="model"),
    "bond_radius_factor": V("", "bond radius / the smaller sphere's radius (the paper's R_eq: 0.5)", lo=0, hi=1,
                            open_lo=True, group="model"),
    "bond_stiffness_ratio": V("", "k_n/k_s of the bonds (the paper's Hertz-Mindlin K_n/K_t at Poisson 0.3: 0.81)",
                              lo=0, hi=100, open_lo=True, group="model"),
    "bond_rupture_moments": V("", "whether the bond moments count toward rupture (Potyondy-Cundall: yes) or only "
                              "the forces (no)", "choice", choices=("yes", "no"), group="model"),
    "absorber_width": V("m", "width of the absorbing bands along the sides and the far end, where the ice is damped "
                        "towards the edge so that waves leave the sheet as they would an endless one; 0: none",
                        lo=0, hi=1000, group="model"),
    "active_zone": V("", "yes: ice at rest outside the zone around the hull sleeps and costs nothing "
                     "(fix active/zone; docs/reference/ship_in_ice.md, Active zone); no: all ice is integrated", "choice",
                     choices=("yes", "no"), group="model"),
    "zone_reach": V("", "active zone: how far the zone reaches beyond the hull's waterline box, in characteristic "
                    "lengths l_c", lo=0, hi=100, group="model"),
    "wake_load": V("", "active zone: a sleeper wakes when its awake neighbours load it above this fraction of a "
                   "bond's rupture force", lo=0, hi=1, open_lo=True, group="model"),
    "sleep_speed": V("", "active zone: ice outside the zone slower than this fraction of the ship speed for one "
                     "heave period falls asleep", lo=0, hi=1, open_lo=True, group="model"),
    "fluid_level": V("", "the water: still (flat, at rest), frozen (the steady double-body flow around the hull, "
                     "carried with the ship; docs/reference/flow_grid.md) or live (the transient VOF around the "
                     "moving hull, run beside the DEM, one snapshot per fluid step)", "choice",
                     choices=("still", "frozen", "live"), group="model"),
    "flow_grid": V("", "frozen: a flow grid file made for this hull and speed (scripts/sample_flow.py); without "
                   "it the runner makes one in CFD/", "file", group="model"),
    "flow_cell_size": V("m", "frozen and live: cell size h of the CFD mesh the runner makes", lo=0.25, hi=16,
                        group="model"),
    "flow_snapshots": V("", "live: the snapshot folder of an earlier live run of this hull and speed "
                        "(CFD_live/couplingGrid), played back instead of running the fluid", "folder", group="model"),
    "live_warmup": V("s", "live: fluid time before the DEM's t = 0; auto: the 10 s speed ramp plus one ship length "
                     "at full speed", lo=0, hi=1e4, open_lo=True, auto=True, group="model"),
    "fluid_ranks": V("", "live: MPI ranks of the fluid run (beside the DEM's)", "integer", 1, 1024, group="model"),
    "flow_max_dt": V("s", "live: the fluid's largest time step, which is the coupling interval; auto: run_hull.py's "
                     "0.4 sqrt(h/g)", lo=0, hi=10, open_lo=True, auto=True, group="model"),
    "rho_water": V("kg/m^3", "water density", lo=500, hi=2000, group="materials"),
    "gravity": V("m/s^2", "gravitational acceleration", lo=0, hi=100, open_lo=True, group="materials"),
    "rho_ice": V("kg/m^3", "ice particle density (below the water's)", lo=100, hi=2000, group="materials"),
    "ice_modulus": V("Pa", "Young's modulus of the Hertz-Mindlin contacts", lo=1e5, hi=1e12, group="materials"),
    "ice_poisson": V("", "Poisson's ratio of the contacts", lo=0, hi=0.5, open_lo=True, group="materials"),
    "ice_restitution": V("", "coefficient of restitution", lo=0.05, hi=1, group="materials"),
    "ice_friction": V("", "static friction, ice-ice and ice-hull", lo=0, hi=2, group="materials"),
    "ice_rolling_friction": V("", "rolling friction coefficient (LIGGGHTS epsd2), ice-ice and ice-hull; 0: none",
                              lo=0, hi=1, group="materials"),
    "bond_gap": V("", "bonding gap as a fraction of the diameter", lo=0, hi=0.5, group="materials"),
    "flexural_modulus": V("Pa", "sea ice's elastic modulus for l_c and Lindqvist", lo=1e6, hi=1e12,
                          group="materials"),
    "flexural_poisson": V("", "Poisson's ratio for l_c and Lindqvist", lo=0, hi=0.5, open_lo=True,
                          group="materials"),
    "hull_length": V("m", "length overall", lo=10, hi=500, group="hull"),
    "hull_breadth": V("m", "breadth", lo=1, hi=100, group="hull"),
    "hull_draught": V("m", "design draught", lo=0.5, hi=50, group="hull"),
    "hull_depth": V("m", "keel to deck", lo=1, hi=60, group="hull"),
    "hull_stem_angle": V("deg", "stem line against the waterline plane", lo=5, hi=89, group="hull"),
    "hull_waterline_angle": V("deg", "half angle of the waterline at the stem", lo=5, hi=89, group="hull"),
    "hull_flare_angle": V("deg", "hull side against the vertical at half the bow length", lo=0, hi=89,
                          group="hull"),
    "hull_stl": V("", "a closed, outward hull STL of one's own (x forward, z = 0 the waterline, stem at x = 0) "
                  "instead of the parametric hull", "file", group="hull"),
}
# what the runner sets itself: never from a case or --var
RUNNER_SET = {"ship_speed": "the ship speed in m/s, which the runner converts from speed_kn",
              "resume_step": "the step of the restart file a resumed run starts from (run_ship_case.py --resume)",
              "hull_waterline_length": "the hull's waterline length (m), measured on its STL (DEM/hull.json)",
              "hull_waterline_breadth": "the hull's waterline breadth (m), measured on its STL (DEM/hull.json)",
              "flexural_length": "the sheet's characteristic length l_c (m) with flexural_modulus (Lindqvist)",
              "flow_snapshot_dir": "live: the folder the fluid run writes its snapshots into (or flow_snapshots)"}


# Named sets of model variables (run_ship_case.py --preset NAME; a --var of the same name wins).
PRESETS = {
    "paper_literal": (
        "Ni et al. (2020) Sec. 2.2 read literally: the bond radius R_eq = r/2 of its Eqs. 15-16; the bond "
        "stiffness its Hertz-Mindlin K (Eqs. 12-13), taken as the secant F/delta of a Hertz contact carrying the "
        "bond's rupture force sigma A (with R_eq, E 1 GPa, nu 0.3, 3 MPa: 4.6 times below E/L0 A, a bond modulus "
        "of 2.2e8 Pa) and its K_n/K_t = 0.81; bonds damped as its contacts, restitution 0.5 (0.24 of critical); "
        "the moments in the rupture criterion and no rolling friction, which it does not specify",
        [("bond_radius_factor", "0.5"), ("bond_modulus", "2.2e8"), ("bond_stiffness_ratio", "0.81"),
         ("bond_damping", "0.24")]),
}


def with_preset(preset, overrides):
    """The --var pairs of a preset (None: none) followed by the overrides, which win."""
    if preset is None:
        return list(overrides)
    if preset not in PRESETS:
        raise CaseError("--preset %s: no such preset; presets: %s" % (preset, ", ".join(sorted(PRESETS))))
    mine = dict(overrides)
    return [(n, v) for n, v in PRESETS[preset][1] if n not in mine] + list(overrides)


def read_variables(path):
    """{NAME: VALUE string} of the file's 'variable NAME index VALUE' lines."""
    return {name: value for name, (value, _) in read_variables_with_lines(path).items()}


def read_variables_with_lines(path):
    """{NAME: (VALUE string, line number)} of the file's 'variable NAME index VALUE' lines."""
    found = {}
    with open(path) as f:
        for number, line in enumerate(f, 1):
            m = re.match(r"\s*variable\s+(\w+)\s+index\s+(\S+)", line)
            if m and m.group(1) not in found:
                found[m.group(1)] = (m.group(2), number)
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


def check_names(overrides, script):
    """CaseError for an override that is no variable of a ship case (with the nearest names)."""
    for name, _ in overrides:
        if name in RUNNER_SET:
            raise CaseError("--var %s: %s is %s; it cannot be set" % (name, name, RUNNER_SET[name]))
        if name not in VARIABLES:
            near = difflib.get_close_matches(name, list(VARIABLES), n=3)
            raise CaseError("--var %s: no such case variable%s (the list: docs/reference/case_variables.md, or "
                            "run_ship_case.py --list-variables)" % (name, "; did you mean %s?" % " or ".join(near)
                                                                    if near else ""))


def check_values(params, where):
    """The parsed values of every known variable in params; CaseError naming each bad one with
    where it was set (where[name]) and what is valid."""
    values, errors = {}, []
    for name, text in params.items():
        if name not in VARIABLES:
            continue
        try:
            values[name] = VARIABLES[name].parse(name, text)
        except CaseError as e:
            errors.append("%s (%s)" % (e, where.get(name, "?")))
    if errors:
        raise CaseError("; ".join(errors))
    return values
