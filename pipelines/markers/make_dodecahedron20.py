#!/usr/bin/python3
"""Writes pipelines/markers/dodecahedron20.yaml: the thesis marker (§4.3.1.1, Table 4.3).

20 LEDs at the vertices of a dodecahedron with one pentagonal face normal to z, numbered, coloured
and connected exactly as in Table 4.3 (colours 1-5 = red, green, blue, yellow, purple). The table
prints coordinates to 6 digits on a sphere of radius sqrt(3)/phi = 1.0705; here they are computed
exactly and scaled to radius_mm = 50 (thesis §5.1). The script checks, before writing, that the
exact coordinates agree with the table, that the neighbours are the geometric edges, that the
colouring is proper, that the "missing colour" column is right, and that all 20 stars are unique.

Usage: /usr/bin/python3 pipelines/markers/make_dodecahedron20.py [output.yaml]
"""
import math
import sys

RADIUS_MM = 50.0
HALF_ANGLE_DEG = 85.0  # not given in the thesis; see the comment written into the file
LED_RADIUS_MM = 1.5

COLOURS = [  # name, default hue class (eq. 4.4 hue, degrees; intervals may wrap through 0)
    ("red", 340.0, 22.0),
    ("green", 90.0, 160.0),
    ("blue", 200.0, 265.0),
    ("yellow", 30.0, 85.0),
    ("purple", 270.0, 330.0),
]

# Table 4.3: no., colour (1-5), x, y, z (printed), missing colour, neighbours.
TABLE = [
    (1, 1, -0.38197, 0.525731, 0.850651, 4, (2, 5, 8)),
    (2, 2, 0.381966, 0.525731, 0.850651, 5, (1, 3, 9)),
    (3, 3, 0.618034, -0.20081, 0.850651, 1, (2, 4, 10)),
    (4, 4, 3.28e-08, -0.64984, 0.850651, 2, (3, 5, 6)),
    (5, 5, -0.61803, -0.20081, 0.850651, 3, (1, 4, 7)),
    (6, 1, -2.29e-08, -1.05146, 0.200811, 5, (4, 12, 13)),
    (7, 2, -1.0, -0.32492, 0.200811, 1, (5, 13, 14)),
    (8, 3, -0.61803, 0.850651, 0.200812, 2, (1, 14, 15)),
    (9, 4, 0.618034, 0.850651, 0.200811, 3, (2, 11, 15)),
    (10, 5, 1.0, -0.32492, 0.200811, 4, (3, 11, 12)),
    (11, 1, 1.0, 0.32492, -0.20081, 2, (9, 10, 18)),
    (12, 2, 0.618034, -0.85065, -0.20081, 3, (6, 10, 19)),
    (13, 3, -0.61803, -0.85065, -0.20081, 4, (6, 7, 20)),
    (14, 4, -1.0, 0.32492, -0.20081, 5, (7, 8, 16)),
    (15, 5, 2.29e-08, 1.051462, -0.20081, 1, (8, 9, 17)),
    (16, 1, -0.61803, 0.200812, -0.85065, 3, (14, 17, 20)),
    (17, 2, -3.28e-08, 0.649839, -0.85065, 4, (15, 16, 18)),
    (18, 3, 0.618034, 0.200812, -0.85065, 5, (11, 17, 19)),
    (19, 4, 0.381966, -0.52573, -0.85065, 1, (12, 18, 20)),
    (20, 5, -0.38197, -0.52573, -0.85065, 2, (13, 16, 19)),
]


def exact_vertices():
    """Exact vertices, table scale (edge 2/phi^2, circumradius sqrt(3)/phi), table numbering."""
    phi = (1 + math.sqrt(5)) / 2
    edge = 2 / phi**2
    R = math.sqrt(3) / phi
    rho1 = edge / (2 * math.sin(math.pi / 5))  # radius of the top and bottom pentagons
    rho2 = phi * rho1  # radius of the two middle rings
    z1 = math.sqrt(R * R - rho1 * rho1)
    z2 = math.sqrt(R * R - rho2 * rho2)
    rings = [  # (angles of LEDs in table order, ring radius, z)
        ([126, 54, -18, -90, -162], rho1, z1),  # LEDs 1-5
        ([-90, -162, 126, 54, -18], rho2, z2),  # LEDs 6-10
        ([18, -54, -126, 162, 90], rho2, -z2),  # LEDs 11-15
        ([162, 90, 18, -54, -126], rho1, -z1),  # LEDs 16-20
    ]
    out = []
    for angles, rho, z in rings:
        for a in angles:
            out.append((rho * math.cos(math.radians(a)), rho * math.sin(math.radians(a)), z))
    return out, R, edge


def check(vertices, edge):
    for (no, _, x, y, z, _, _), v in zip(TABLE, vertices):
        err = max(abs(a - b) for a, b in zip((x, y, z), v))
        assert err < 2e-5, "LED %d: exact %s vs table %s" % (no, v, (x, y, z))
    colour = {row[0]: row[1] for row in TABLE}
    nbrs = {row[0]: set(row[6]) for row in TABLE}
    stars = {}
    for no, c, _, _, _, missing, nb in TABLE:
        geo = {j + 1 for j, w in enumerate(vertices)
               if j + 1 != no and abs(math.dist(vertices[no - 1], w) - edge) < 1e-9}
        assert geo == set(nb), "LED %d: table neighbours %s, geometric %s" % (no, nb, geo)
        assert all(no in nbrs[n] for n in nb), "LED %d: neighbours not symmetric" % no
        around = sorted(colour[n] for n in nb)
        assert c not in around and len(set(around)) == 3, "LED %d: colouring not proper" % no
        assert {1, 2, 3, 4, 5} - {c} - set(around) == {missing}, "LED %d: missing colour" % no
        key = (c, tuple(around))
        assert key not in stars, "LED %d has the star of LED %d" % (no, stars[key])
        stars[key] = no
    assert len(stars) == 20


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "pipelines/markers/dodecahedron20.yaml"
    vertices, R, edge = exact_vertices()
    check(vertices, edge)
    s = RADIUS_MM / R
    lines = [
        "# The thesis marker (§4.3.1.1, Table 4.3): 20 RGB LEDs at the vertices of a dodecahedron",
        "# inscribed in the icosahedral housing, five colours, every star (an LED and its three",
        "# neighbours) unique. Numbering, colours and neighbours are those of Table 4.3; positions",
        "# are exact, scaled to the 50 mm radius of the demonstrator marker (§5.1).",
        "# Generated by pipelines/markers/make_dodecahedron20.py (which checks the table); do not edit.",
        "name: dodecahedron20",
        "radius_mm: %g" % RADIUS_MM,
        "# Not in the thesis: the LEDs sit on flat faces, so nothing beyond 90 deg can be seen. The",
        "# thesis requires one complete star (an LED and its 3 neighbours, up to 79 deg from the",
        "# viewing direction on a dodecahedron) to be always visible (§4.3.1.6), hence 85 deg.",
        "emission_half_angle_deg: %g" % HALF_ANGLE_DEG,
        "led_radius_mm: %g" % LED_RADIUS_MM,
        "# Default hue classes (eq. 4.4 hue, degrees), Fig. 4.9; per camera they are refined by",
        "# colour calibration (§5.2.2.1) and stored in the rig calibration file.",
        "colours:",
    ]
    for name, lo, hi in COLOURS:
        lines.append("  - {name: %s, hue_min_deg: %g, hue_max_deg: %g}" % (name, lo, hi))
    lines.append("leds:")
    for (no, c, _, _, _, _, nb), v in zip(TABLE, vertices):
        p = ", ".join("%.6f" % (s * a + 0.0) for a in v)
        lines.append("  - {id: %d, colour: %s, position_mm: [%s], neighbours: [%s]}"
                     % (no, COLOURS[c - 1][0], p, ", ".join(str(n) for n in nb)))
    with open(out, "w") as f:
        f.write("\n".join(lines) + "\n")
    print("wrote %s: 20 LEDs, radius %g mm, edge %.4f mm, 20 unique stars" % (out, RADIUS_MM, edge * s))


if __name__ == "__main__":
    main()
