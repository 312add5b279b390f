#!/usr/bin/python3
"""Writes a closed, outward-oriented, watertight ASCII STL (metres) of a parametric
icebreaker hull with the main dimensions of Ni et al. (2020), Table 1: a raked
straight stem, a flared bow, a parallel middle body and a tapering transom stern.

Coordinates: x forward (bow at the largest x), y to port, z up; z = 0 is the
design waterline (keel at z = -T); the stem meets the waterline at x = 0 and the
ship lies at x < 0.  Geometry and angle definitions: docs/reference/hull.md.

The STL is read back, checked (closed, every edge shared by two oppositely
oriented triangles, positive signed volume) and measured from its triangles
alone; the measured main dimensions, angles, bow length, displaced volume and
wetted surface are printed (and written as JSON with --json).
"""

import argparse
import json
import os
import sys
import time

from icefoam import hull, materials, stl


def main(argv=None):
    ap = argparse.ArgumentParser(prog="make_hull", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True, help="STL file to write (ASCII)")
    ap.add_argument("--length", type=float, default=124.0, help="length overall, m (default 124)")
    ap.add_argument("--breadth", type=float, default=22.0, help="breadth, m (default 22)")
    ap.add_argument("--draught", type=float, default=7.8, help="design draught T, m (default 7.8)")
    ap.add_argument("--depth", type=float, default=13.0,
                    help="hull height above the keel, m; deck at z = depth - T (default 13)")
    ap.add_argument("--stem-angle", type=float, default=20.0,
                    help="stem line vs waterline plane at the waterline, deg (default 20)")
    ap.add_argument("--waterline-angle", type=float, default=34.0,
                    help="half angle of the design waterline at the stem, deg (default 34)")
    ap.add_argument("--flare-angle", type=float, default=53.0,
                    help="hull surface vs vertical in the frame at half the bow length, at the waterline, "
                         "deg (default 53)")
    ap.add_argument("--resolution", type=float, default=1.0,
                    help="target triangle edge length, m (default 1.0; h/4 along the waterline at the stem)")
    ap.add_argument("--stern-length", type=float, default=None, help="length of the stern taper, m "
                    "(default 0.2 x length)")
    ap.add_argument("--transom-breadth-ratio", type=float, default=0.8,
                    help="transom breadth / breadth (default 0.8)")
    ap.add_argument("--transom-immersion", type=float, default=None,
                    help="depth of the transom's lower edge below the waterline, m (default 0.3 x draught)")
    ap.add_argument("--name", default="hull", help="solid name in the STL (default hull)")
    ap.add_argument("--json", help="also write the parameters and measured values to this JSON file")
    a = ap.parse_args(argv)

    t0 = time.time()
    try:
        p = hull.HullParams(length=a.length, breadth=a.breadth, draught=a.draught, depth=a.depth,
                            stem_angle=a.stem_angle, waterline_angle=a.waterline_angle,
                            flare_angle=a.flare_angle, resolution=a.resolution, stern_length=a.stern_length,
                            transom_breadth_ratio=a.transom_breadth_ratio, transom_immersion=a.transom_immersion)
        tris, p = hull.make_hull(p)
    except hull.HullError as e:
        sys.exit("make_hull: %s" % e)
    stl.write_stl(a.out, tris, a.name)

    back = stl.read_stl(a.out)
    try:
        topo = stl.check_closed(back, a.out)
        stl.check_outward(back, a.out)
    except stl.MeshError as e:
        sys.exit("make_hull: written STL failed its check: %s" % e)
    m = hull.measure_all(back)
    dt = time.time() - t0

    rho = materials.DEFAULT["rho_water"]
    print("wrote %s: %d triangles, %d vertices, closed (Euler characteristic %d), outward "
          "(enclosed volume %.1f m^3)" % (a.out, topo["triangles"], topo["vertices"],
                                          topo["euler_characteristic"], m["enclosed_volume"]))
    print("coordinates: x forward, y port, z up; z = 0 design waterline, stem at the waterline at x = 0")
    print("%-34s %12s %12s" % ("measured from the STL", "measured", "requested"))
    rows = [("length overall L [m]", m["L"], p.length),
            ("breadth B [m]", m["B"], p.breadth),
            ("draught T [m]", m["T"], p.draught),
            ("depth (keel to deck) [m]", m["depth"], p.depth),
            ("stem angle phi [deg]", m["stem_angle"], p.stem_angle),
            ("waterline entrance angle alpha [deg]", m["waterline_angle"], p.waterline_angle),
            ("flare angle beta [deg]", m["flare_angle"], p.flare_angle)]
    for name, meas, req in rows:
        print("%-34s %12.3f %12.3f" % (name, meas, req))
    print("flare measured in the frame x = %.3f m (half the bow length aft of the stem), at z = 0"
          % m["flare_station_x"])
    print("bow length (stem to full breadth at the waterline) [m] %10.3f" % m["bow_length"])
    print("  (the shoulder is raked parallel to the stem: full breadth at x = %.2f m at the keel, "
          "%.2f m at the deck)" % (-p.draught / p.tan_stem - p.bow_length, p.x_stem_head - p.bow_length))
    print("waterline length LWL [m]                   %10.3f" % m["LWL"])
    print("x range of the hull [m]                    %10.3f .. %.3f" % (m["x_min"], m["x_max"]))
    print("displaced volume [m^3]                     %10.1f  (%.0f t at %.0f kg/m^3)"
          % (m["displaced_volume"], m["displaced_volume"] * rho / 1000.0, rho))
    print("wetted surface area (below z = 0) [m^2]    %10.1f" % m["wetted_area"])
    print("waterplane area [m^2]                      %10.1f" % m["waterplane_area"])
    print("block coefficient V/(LWL B T)              %10.4f" % m["block_coefficient"])
    print("normal angle psi = atan(tan phi/sin alpha) %10.3f deg (Lindqvist)" % m["normal_angle"])
    print("triangles: smallest angle %.2f deg, largest aspect ratio (longest edge / its altitude) %.2f"
          % (m["min_angle_deg"], m["max_aspect_ratio"]))
    print("time %.2f s" % dt)
    if a.json:
        with open(a.json, "w") as f:
            json.dump(dict(stl=os.path.abspath(a.out), parameters=p.as_dict(), measured=m, topology=topo), f,
                      indent=1, sort_keys=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
