#!/usr/bin/env python3
"""Writes the hostile-input corpus (tests/hostile/corpus/) from the shipped pose CSV, rig
calibration and marker files: each file is one hostile or unlucky case. bad/ files must be
refused with a message naming the file (and the fragment in <name>.expect when there is one);
good/ files must be accepted. Run from the repository root; the output is checked in."""
import math
import os
import re
import shutil

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
OUT = os.path.join(ROOT, "tests", "hostile", "corpus")
POSES = open(os.path.join(ROOT, "pipelines/data/spray_poses.csv")).read().splitlines()[:40]
IO = open(os.path.join(ROOT, "pipelines/data/spray_io.csv")).read()
RIG = open(os.path.join(ROOT, "pipelines/rigs/demonstrator.yaml")).read()
MARKER = open(os.path.join(ROOT, "pipelines/markers/dodecahedron20.yaml")).read()
HEADER, ROWS = POSES[0], POSES[1:]


def put(kind, verdict, name, data, expect=None):
    d = os.path.join(OUT, kind, verdict)
    os.makedirs(d, exist_ok=True)
    mode = "wb" if isinstance(data, bytes) else "w"
    with open(os.path.join(d, name), mode) as f:
        f.write(data)
    if expect:
        with open(os.path.join(d, name + ".expect"), "w") as f:
            f.write(expect)


def poses(header=HEADER, rows=ROWS):
    return "\n".join([header] + rows) + "\n"


def edit_row(i, col, value):
    rows = list(ROWS)
    f = rows[i].split(",")
    f[col] = value
    rows[i] = ",".join(f)
    return rows


def csv_cases():
    k = "poses"
    put(k, "bad", "dup_header_beyond_row.csv", poses(HEADER + ",x"), "named twice (columns 3 and 11)")
    put(k, "bad", "dup_header_status.csv", poses(HEADER.replace("qz,status", "status,x,y,z")),
        "named twice")
    put(k, "bad", "dup_header_frame.csv", poses("frame," + HEADER), "column 'frame' is named twice")
    put(k, "bad", "bom_dup_header.csv", "\ufeff" + poses(HEADER + ",t"), "column 't' is named twice")
    put(k, "bad", "short_row.csv", poses(rows=ROWS[:5] + [",".join(ROWS[5].split(",")[:6])] + ROWS[6:]),
        ":7: 6 fields, the header has 10")
    put(k, "bad", "long_row.csv", poses(rows=ROWS[:3] + [ROWS[3] + ",17"] + ROWS[4:]),
        ":5: 11 fields, the header has 10")
    put(k, "bad", "nan_x.csv", poses(rows=edit_row(2, 2, "nan")), "column 'x'")
    put(k, "bad", "inf_y.csv", poses(rows=edit_row(2, 3, "inf")), "column 'y'")
    put(k, "bad", "overflow_z.csv", poses(rows=edit_row(2, 4, "1e999")), "column 'z'")
    put(k, "bad", "text_in_number.csv", poses(rows=edit_row(4, 2, "800.1mm")), "column 'x'")
    put(k, "bad", "hex_number.csv", poses(rows=edit_row(4, 5, "0x1")), "column 'qw'")
    put(k, "bad", "empty_field_ok_pose.csv", poses(rows=edit_row(4, 2, "")), "column 'x'")
    put(k, "bad", "missing_status_column.csv",
        "\n".join([HEADER.rsplit(",", 1)[0]] + [r.rsplit(",", 1)[0] for r in ROWS]) + "\n",
        "no column 'status'")
    put(k, "bad", "empty.csv", "", "empty file")
    put(k, "bad", "only_comments.csv", "# nothing\n\n# here\n", "empty file")
    put(k, "bad", "zero_quaternion.csv", poses(rows=edit_row(1, 5, "0") and
                                              [",".join(ROWS[1].split(",")[:5] + ["0", "0", "0", "0", "ok"])] + ROWS[2:]),
        "quaternion norm")
    put(k, "bad", "frame_huge.csv", poses(rows=edit_row(3, 0, "1e30")), "frame")
    put(k, "bad", "frame_fraction.csv", poses(rows=edit_row(3, 0, "2.5")), "frame")
    put(k, "bad", "leds_negative.csv",
        poses(HEADER + ",leds", [r + ",-5" for r in ROWS]), "leds '")
    put(k, "bad", "leds_huge.csv",
        poses(HEADER + ",leds", [r + ",1e20" for r in ROWS]), "leds '")
    put(k, "bad", "binary_garbage.csv", bytes((i * 73 + 11) % 256 for i in range(4096)))
    put(k, "bad", "nul_bytes.csv", poses().encode().replace(b"800.", b"8\x00\x00.", 3), "column")
    put(k, "bad", "long_field.csv", poses(rows=edit_row(2, 2, "9" * 200000)), "column 'x'")
    put(k, "bad", "header_only_commas.csv", ",,,,,,,,,\n" + "\n".join(ROWS) + "\n", "no column")
    put(k, "bad", "cr_only_line_ends.csv", poses().replace("\n", "\r"), "named twice")
    put(k, "bad", "quoted_number.csv", poses(rows=edit_row(2, 2, '"800.5"')), "column 'x'")
    put(k, "bad", "wide_header_short_rows.csv",
        poses(HEADER + "," + ",".join("c%d" % i for i in range(5000))), "fields, the header has 5010")
    put(k, "bad", "trailing_garbage_field.csv", poses(rows=[r + ",,x" for r in ROWS]),
        "12 fields, the header has 10")
    put(k, "bad", "utf16.csv", poses().encode("utf-16"))
    put(k, "good", "bom.csv", "\ufeff" + poses())
    put(k, "good", "crlf.csv", poses().replace("\n", "\r\n"))
    put(k, "good", "trailing_commas.csv", "\n".join([HEADER] + [r + ",," for r in ROWS]) + "\n")
    put(k, "good", "extra_columns_and_comments.csv",
        "# exported by hand\n\n" + poses(HEADER + ",note", [r + ",hello" for r in ROWS]))
    put(k, "good", "t_s_alias.csv", poses(HEADER.replace(",t,", ",t_s,")))
    put(k, "good", "spaces_around_fields.csv",
        poses(", ".join(HEADER.split(",")), [" , ".join(r.split(",")) for r in ROWS]))

    k = "io"
    io_rows = IO.splitlines()
    put(k, "bad", "dup_header.csv", "t,signal,value,t\n" + "\n".join(r + ",1" for r in io_rows[1:]) + "\n",
        "column 't' is named twice (columns 1 and 4)")
    put(k, "bad", "dup_beyond_row.csv", "t,signal,value,signal\n" + "\n".join(io_rows[1:]) + "\n",
        "named twice")
    put(k, "bad", "short_row.csv", "t,signal,value\n1.0,spray\n", ":2: 2 fields, the header has 3")
    put(k, "bad", "empty_signal.csv", "t,signal,value\n1.0,,1\n", "empty signal name")
    put(k, "bad", "nan_value.csv", "t,signal,value\n1.0,spray,nan\n", "column 'value'")
    put(k, "bad", "no_value_column.csv", "t,signal\n1.0,spray\n", "no column 'value'")
    put(k, "bad", "binary.csv", bytes(range(256)) * 8)
    put(k, "good", "bom_crlf.csv", "\ufeff" + IO.replace("\n", "\r\n"))


def rig_edit(pattern, repl, count=1):
    out, n = re.subn(pattern, repl, RIG, count=count, flags=re.M)
    assert n, pattern
    return out


def matrix_edit(key, data):
    return rig_edit(r"(%s: !!opencv-matrix\n(?:   .*\n)*?   data: )\[[^\]]*\]" % key, r"\g<1>" + data)


def rig_cases():
    k = "calibration"
    head = "%YAML:1.0\n---\n"
    put(k, "bad", "nested_brackets.yaml", head + "image_width: " + "[" * 50000 + "\n", "nested deeper than 64")
    put(k, "bad", "nested_braces.yaml", head + "a: " + "{b: " * 50000 + "\n", "nested deeper than 64")
    put(k, "bad", "nested_block.yaml", head + "a:\n" + "".join("  " * i + "- \n" for i in range(1, 300)),
        "nested deeper than 64")
    put(k, "bad", "nested_dashes.yaml", head + "a: \n  " + "- " * 50000 + "x\n", "nested deeper than 64")
    put(k, "bad", "nested_json.json", '{"a": ' + "[" * 50000 + "\n", "nested deeper than 64")
    put(k, "bad", "nested_xml.xml", '<?xml version="1.0"?>\n<opencv_storage>' + "<a>" * 50000 + "\n",
        "nested deeper than 64")
    put(k, "bad", "image_width_wraps.yaml", rig_edit(r"^image_width: .*$", "image_width: 99999999999"),
        "image_width is 99999999999")
    put(k, "bad", "image_width_negative.yaml", rig_edit(r"^image_width: .*$", "image_width: -1024"), "image_width")
    put(k, "bad", "image_width_zero.yaml", rig_edit(r"^image_width: .*$", "image_width: 0"), "image_width")
    put(k, "bad", "image_width_fraction.yaml", rig_edit(r"^image_width: .*$", "image_width: 1024.5"), "image_width")
    put(k, "bad", "image_width_text.yaml", rig_edit(r"^image_width: .*$", "image_width: wide"), "image_width")
    put(k, "bad", "image_height_huge.yaml", rig_edit(r"^image_height: .*$", "image_height: 70000"),
        "image_height is 70000")
    put(k, "bad", "image_height_wraps.yaml", rig_edit(r"^image_height: .*$", "image_height: 4294968064"),
        "image_height is 4294968064")
    put(k, "bad", "camera_count_wraps.yaml", rig_edit(r"^camera_count: .*$", "camera_count: 4294967298"),
        "camera_count is 4294967298")
    put(k, "bad", "camera_count_zero.yaml", rig_edit(r"^camera_count: .*$", "camera_count: 0"), "camera_count")
    put(k, "bad", "camera_count_65.yaml", rig_edit(r"^camera_count: .*$", "camera_count: 65"), "camera_count")
    put(k, "bad", "camera_count_3_of_2.yaml", rig_edit(r"^camera_count: .*$", "camera_count: 3"), "camera 2 is missing")
    put(k, "bad", "k_nan.yaml", matrix_edit("camera_0_K", "[ .nan, 0., 515., 0., 1719., 381., 0., 0., 1. ]"),
        "camera_0_K")
    put(k, "bad", "k_negative_focal.yaml",
        matrix_edit("camera_0_K", "[ -1721., 0., 515., 0., 1719., 381., 0., 0., 1. ]"), "camera_0_K")
    put(k, "bad", "k_focal_huge.yaml",
        matrix_edit("camera_1_K", "[ 1e12, 0., 515., 0., 1e12, 381., 0., 0., 1. ]"), "camera_1_K")
    put(k, "bad", "k_principal_far.yaml",
        matrix_edit("camera_0_K", "[ 1721., 0., 5e7, 0., 1719., 381., 0., 0., 1. ]"), "principal point")
    put(k, "bad", "k_wrong_shape.yaml",
        rig_edit(r"(camera_0_K: !!opencv-matrix\n   rows: )3", r"\g<1>2"), "camera_0_K")
    put(k, "bad", "k_last_row.yaml",
        matrix_edit("camera_0_K", "[ 1721., 0., 515., 0., 1719., 381., 0., 0., 0. ]"), "camera_0_K")
    put(k, "bad", "r_not_orthonormal.yaml",
        matrix_edit("camera_0_R", "[ 1., 0., 0., 0., 2., 0., 0., 0., 1. ]"), "camera_0_R")
    put(k, "bad", "r_reflection.yaml",
        matrix_edit("camera_1_R", "[ 1., 0., 0., 0., 1., 0., 0., 0., -1. ]"), "camera_1_R")
    put(k, "bad", "t_huge.yaml", matrix_edit("camera_0_t", "[ 1e300, 0., 0. ]"), "camera_0_t")
    put(k, "bad", "t_inf.yaml", matrix_edit("camera_0_t", "[ .inf, 0., 0. ]"), "camera_0_t")
    put(k, "bad", "dist_huge.yaml", matrix_edit("camera_0_dist", "[ 1e9, 0., 0., 0., 0. ]"), "camera_0_dist")
    put(k, "bad", "dist_four.yaml",
        rig_edit(r"(camera_0_dist: !!opencv-matrix\n   rows: 1\n   cols: )5(\n   dt: d\n   data: \[)[^\]]*\]",
                 r"\g<1>4\g<2> 0., 0., 0., 0. ]"), "camera_0_dist")
    put(k, "bad", "missing_camera_1_t.yaml",
        rig_edit(r"camera_1_t: !!opencv-matrix\n(   .*\n)*", ""), "camera_1_t")
    put(k, "bad", "empty.yaml", "")
    put(k, "bad", "binary.yaml", bytes((i * 131 + 7) % 256 for i in range(8192)))
    put(k, "bad", "truncated.yaml", RIG[: len(RIG) // 2])
    put(k, "bad", "not_opencv.yaml", "just: [a, list]\n", "not a valid OpenCV FileStorage file")
    put(k, "bad", "hue_not_sequence.yaml", RIG + "camera_0_hue_classes: 7\n", "hue_classes")
    put(k, "bad", "hue_limits_huge.yaml",
        RIG + "camera_0_hue_classes:\n  - { colour: red, min_deg: 1e9, max_deg: 20 }\n"
        "camera_1_hue_classes:\n  - { colour: red, min_deg: 340, max_deg: 20 }\n", "hue")
    put(k, "good", "demonstrator_copy.yaml", RIG)


def marker_scaled(scale, radius):
    def pos(m):
        v = [float(x) * scale for x in m.group(1).split(",")]
        return "position_mm: [%s]" % ", ".join("%.9g" % x for x in v)
    s = re.sub(r"position_mm: \[([^\]]*)\]", pos, MARKER)
    s = re.sub(r"^radius_mm: .*$", "radius_mm: %s" % radius, s, flags=re.M)
    s = re.sub(r"^led_radius_mm: .*$", "led_radius_mm: %s" % min(1.5, float(radius)), s, flags=re.M)
    return s


def marker_edit(pattern, repl):
    out, n = re.subn(pattern, repl, MARKER, count=1, flags=re.M)
    assert n, pattern
    return out


def marker_cases():
    k = "marker"
    put(k, "bad", "nested_brackets.yaml", "radius_mm: " + "[" * 50000 + "\n", "nested deeper than 64")
    put(k, "bad", "nested_braces.yaml", "radius_mm: " + "{a: " * 50000 + "\n", "nested deeper than 64")
    put(k, "bad", "nested_dashes.yaml", "leds:\n  " + "- " * 50000 + "x\n", "nested deeper than 64")
    put(k, "bad", "radius_tiny.yaml", marker_scaled(1e-6 / 50, "1e-6"), "radius_mm is 1e-06")
    put(k, "bad", "radius_huge.yaml", marker_scaled(1e12 / 50, "1e12"), "radius_mm is 1e+12")
    put(k, "bad", "radius_nan.yaml", marker_edit(r"^radius_mm: .*$", "radius_mm: .nan"), "radius_mm")
    put(k, "bad", "radius_negative.yaml", marker_edit(r"^radius_mm: .*$", "radius_mm: -50"), "radius_mm")
    # LED 2 moved onto LED 1 (still on the sphere).
    p1 = re.search(r"id: 1, colour: red, position_mm: (\[[^\]]*\])", MARKER).group(1)
    put(k, "bad", "leds_coincide.yaml",
        re.sub(r"(id: 2, colour: green, position_mm: )\[[^\]]*\]", r"\g<1>" + p1, MARKER),
        "LEDs 1 and 2 are 0 mm apart")
    # LED 2 rotated to 0.5 mm from LED 1 about the sphere's centre.
    v = [float(x) for x in p1.strip("[]").split(",")]
    ang = 2 * math.asin(0.25 / math.hypot(v[0], v[1]))  # a 0.5 mm chord about the z axis
    near = [v[0] * math.cos(ang) - v[1] * math.sin(ang), v[0] * math.sin(ang) + v[1] * math.cos(ang), v[2]]
    put(k, "bad", "leds_half_mm_apart.yaml",
        re.sub(r"(id: 2, colour: green, position_mm: )\[[^\]]*\]",
               r"\g<1>[%.6f, %.6f, %.6f]" % tuple(near), MARKER), "LEDs 1 and 2 are 0.5 mm apart")
    put(k, "bad", "led_radius_zero.yaml", marker_edit(r"^led_radius_mm: .*$", "led_radius_mm: 0"), "led_radius_mm")
    put(k, "bad", "led_radius_huge.yaml", marker_edit(r"^led_radius_mm: .*$", "led_radius_mm: 500"),
        "led_radius_mm")
    put(k, "bad", "emission_zero.yaml",
        marker_edit(r"^emission_half_angle_deg: .*$", "emission_half_angle_deg: 0"), "emission_half_angle_deg")
    put(k, "bad", "duplicate_id.yaml", marker_edit(r"\{id: 20,", "{id: 19,"), "LED 19 is listed twice")
    put(k, "bad", "neighbour_missing.yaml",
        marker_edit(r"neighbours: \[13, 16, 19\]", "neighbours: [13, 16, 42]"), "which is no LED")
    put(k, "bad", "neighbour_asymmetric.yaml",
        marker_edit(r"neighbours: \[2, 5, 8\]", "neighbours: [2, 5, 9]"), "neighbours must be symmetric")
    put(k, "bad", "unknown_colour.yaml", marker_edit(r"\{id: 4, colour: yellow", "{id: 4, colour: cyan"),
        "LED 4 has colour 'cyan'")
    put(k, "bad", "position_two.yaml",
        marker_edit(r"position_mm: \[0.000000, -30.353100, 39.732724\]", "position_mm: [0, 1]"),
        "position_mm must be a list of 3 numbers")
    put(k, "bad", "id_huge.yaml", marker_edit(r"\{id: 20,", "{id: 99999999999999999999,"), "wrong type")
    put(k, "bad", "empty.yaml", "", "expected a mapping")
    put(k, "bad", "a_list.yaml", "- 1\n- 2\n", "expected a mapping")
    put(k, "bad", "binary.yaml", bytes((i * 97 + 3) % 256 for i in range(8192)))
    put(k, "bad", "tab_indent.yaml", MARKER.replace("  - {id: 1,", "\t- {id: 1,"), "not valid YAML")
    put(k, "bad", "unterminated_quote.yaml", marker_edit(r"^name: .*$", 'name: "dodecahedron'),
        "has no 'radius_mm'")
    bomb = "a: &a [x, x, x, x, x, x, x, x, x, x]\n"
    for i, (n, p) in enumerate(zip("bcdefghi", "abcdefgh")):
        bomb += "%s: &%s [%s]\n" % (n, n, ", ".join(["*" + p] * 10))
    put(k, "bad", "alias_bomb.yaml", MARKER.replace("leds:", "junk:\n" +
        "".join("  " + l + "\n" for l in bomb.splitlines()) + "leds_: 1\nleds:", 1).replace(
        "leds:\n", "leds: *i\nleds_unused:\n", 1), "an LED must be a map")
    put(k, "good", "dodecahedron_copy.yaml", MARKER)
    put(k, "good", "radius_10mm.yaml", marker_scaled(10 / 50, "10"))


if __name__ == "__main__":
    shutil.rmtree(OUT, ignore_errors=True)
    csv_cases()
    rig_cases()
    marker_cases()
    n = sum(len([f for f in fs if not f.endswith(".expect")]) for _, _, fs in os.walk(OUT))
    print("wrote %d cases into %s" % (n, os.path.relpath(OUT, ROOT)))
