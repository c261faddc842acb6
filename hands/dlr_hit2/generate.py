#!/usr/bin/env python3
"""Writes dlr_hit2.urdf and meshes/*.obj from the numbers of docs/dlr-hit2.md (shared docs).

Run it again after changing a number here; the outputs are committed so that nothing needs Python.
Finger base rotations: the doc gives R rounded to 6 digits; we take the nearest rotation (polar
decomposition), convert it to URDF rpy (R = Rz(yaw) Ry(pitch) Rx(roll)) and check the round trip
against the doc's matrix (max abs error printed; must stay below 1e-6).
"""
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))

FINGERS = [
    ("thumb", (0.06256906, 0.08004465, -0.04454455),
     [[-0.429051, 0.571047, 0.699872], [0.187173, 0.8142, -0.549586], [-0.883675, -0.104803, -0.456218]]),
    ("index", (-0.00252988, 0.10874355, -0.03680013),
     [[0, 0.087156, -0.996195], [0, 0.996195, 0.087156], [1, 0, 0]]),
    ("middle", (-0.0037, 0.11904355, -0.01), [[0, 0, -1], [0, 1, 0], [1, 0, 0]]),
    ("ring", (-0.00252988, 0.11404355, 0.01680014),
     [[0, -0.087156, -0.996195], [0, 0.996195, -0.087156], [1, 0, 0]]),
    ("little", (0.00097157, 0.09504354, 0.04339631),
     [[0, -0.173648, -0.984808], [0, 0.984808, -0.173648], [1, 0, 0]]),
]
ABD = 0.2617993878
PROX = 1.4835298642
MED = 1.1344640138
VEL = 2 * math.pi
EFFORT = 1.0


def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def transpose(a):
    return [[a[j][i] for j in range(3)] for i in range(3)]


def inverse(a):
    det = (a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
           + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]))
    c = [[0.0] * 3 for _ in range(3)]
    for i in range(3):
        for j in range(3):
            m = [[a[r][s] for s in range(3) if s != j] for r in range(3) if r != i]
            c[i][j] = (-1) ** (i + j) * (m[0][0] * m[1][1] - m[0][1] * m[1][0])
    return [[c[j][i] / det for j in range(3)] for i in range(3)]


def nearest_rotation(r):
    # Newton iteration for the polar factor: X <- (X + X^-T) / 2.
    x = [row[:] for row in r]
    for _ in range(50):
        xit = transpose(inverse(x))
        x = [[0.5 * (x[i][j] + xit[i][j]) for j in range(3)] for i in range(3)]
    return x


def rpy_from_matrix(r):
    pitch = math.atan2(-r[2][0], math.hypot(r[0][0], r[1][0]))
    if abs(math.cos(pitch)) > 1e-9:
        roll = math.atan2(r[2][1], r[2][2])
        yaw = math.atan2(r[1][0], r[0][0])
    else:  # gimbal lock: roll and yaw share one axis; put it all in yaw
        roll = 0.0
        yaw = math.atan2(-r[0][1], r[1][1])
    return roll, pitch, yaw


def matrix_from_rpy(roll, pitch, yaw):
    cr, sr, cp, sp, cy, sy = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch), math.cos(yaw), math.sin(yaw)
    rx = [[1, 0, 0], [0, cr, -sr], [0, sr, cr]]
    ry = [[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]]
    rz = [[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]]
    return matmul(rz, matmul(ry, rx))


def hull_faces(pts):
    """Outward triangles of the convex hull of a few points (brute force over triples)."""
    n = len(pts)
    faces = []
    for i in range(n):
        for j in range(i + 1, n):
            for k in range(j + 1, n):
                a, b, c = pts[i], pts[j], pts[k]
                u = [b[t] - a[t] for t in range(3)]
                v = [c[t] - a[t] for t in range(3)]
                nrm = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
                if math.sqrt(sum(x * x for x in nrm)) < 1e-12:
                    continue
                side = [sum(nrm[t] * (p[t] - a[t]) for t in range(3)) for p in pts]
                if all(s <= 1e-12 for s in side):
                    faces.append((i, j, k, [s for s in side]))
                elif all(s >= -1e-12 for s in side):
                    faces.append((i, k, j, [s for s in side]))
    # Coplanar faces (quads) give several triangulations; keep a fan per plane without overlap:
    # keep a triangle only if no other point lies on its plane strictly inside it is hard to test,
    # so instead keep triangles whose plane has exactly 3 points, and fan the planes with more.
    out = []
    planes = {}
    for (i, j, k, side) in faces:
        onplane = tuple(sorted(m for m in range(n) if abs(side[m]) <= 1e-12))
        planes.setdefault(onplane, (i, j, k))
    for onplane, (i, j, k) in planes.items():
        if len(onplane) == 3:
            out.append((i, j, k))
            continue
        # Order the coplanar points around their centroid, seen from outside (normal of (i,j,k)).
        a, b, c = pts[i], pts[j], pts[k]
        u = [b[t] - a[t] for t in range(3)]
        v = [c[t] - a[t] for t in range(3)]
        nrm = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
        cen = [sum(pts[m][t] for m in onplane) / len(onplane) for t in range(3)]
        e1 = [pts[onplane[0]][t] - cen[t] for t in range(3)]
        e2 = [nrm[1] * e1[2] - nrm[2] * e1[1], nrm[2] * e1[0] - nrm[0] * e1[2], nrm[0] * e1[1] - nrm[1] * e1[0]]
        ang = sorted(onplane, key=lambda m: math.atan2(sum((pts[m][t] - cen[t]) * e2[t] for t in range(3)),
                                                      sum((pts[m][t] - cen[t]) * e1[t] for t in range(3))))
        for q in range(1, len(ang) - 1):
            out.append((ang[0], ang[q], ang[q + 1]))
    return out


def write_obj(name, pts, comment):
    faces = hull_faces(pts)
    with open(os.path.join(HERE, "meshes", name), "w") as f:
        f.write("# %s\n# Convex; in the link frame; metres. Generated by ../generate.py.\n" % comment)
        for p in pts:
            f.write("v %.6f %.6f %.6f\n" % tuple(p))
        for (i, j, k) in faces:
            f.write("f %d %d %d\n" % (i + 1, j + 1, k + 1))


def frustum_y(x0, z0, x1, z1, y0, y1):
    """Corners of a frustum along y: half extents (x0, z0) at y0 and (x1, z1) at y1."""
    return ([(sx * x0, y0, sz * z0) for sx in (-1, 1) for sz in (-1, 1)] +
            [(sx * x1, y1, sz * z1) for sx in (-1, 1) for sz in (-1, 1)])


def main():
    write_obj("proximal.obj", frustum_y(0.010, 0.012, 0.010, 0.010, 0.0, 0.055),
              "DLR-HIT II proximal link: x +-0.010, y 0..0.055, z +-0.012 tapering to +-0.010")
    write_obj("medial.obj", frustum_y(0.010, 0.010, 0.010, 0.010, 0.0, 0.025),
              "DLR-HIT II medial link: x +-0.010, y 0..0.025, z +-0.010")
    write_obj("distal.obj", frustum_y(0.010, 0.010, 0.007, 0.007, 0.0, 0.025),
              "DLR-HIT II distal link: x, z +-0.010 at y = 0 tapering to +-0.007 at y = 0.025")
    write_obj("palm.obj", frustum_y(0.03, 0.04, 0.02, 0.06, 0.0, 0.115),
              "DLR-HIT II palm frustum, hand frame: (+-0.03, 0, +-0.04) to (+-0.02, 0.115, +-0.06)")
    write_obj("palm_thumb_wedge.obj",
              [(0.08, 0.08, -0.04), (0.03, 0.03, -0.04), (0.08, 0.08, -0.06), (0.02, 0.10, 0.02),
               (0.02, 0.10, -0.05), (0.03, 0.03, 0.02)],
              "DLR-HIT II palm wedge under the thumb base, hand frame")

    o = []
    o.append('<?xml version="1.0"?>')
    o.append("<!-- DLR/HIT Hand II (right hand), from docs/dlr-hit2.md. Generated by generate.py: edit that, not this.")
    o.append("     Root link palm = the hand (wrist) frame: fingers along +y, palm faces +x (fingers curl to +x).")
    o.append("     Per finger f: palm -fixed-> f_base (the doc's p, R) -f_abduction(+z)-> f_abd_link")
    o.append("     -f_proximal(-x)-> f_proximal -f_medial(-x, y 0.055)-> f_medial -f_distal(-x, y 0.025, mimics")
    o.append("     f_medial 1:1)-> f_distal -fixed (0, 0.025, -0.007)-> f_tip (the fingertip reference point).")
    o.append("     Collision = visual = the original implementation's convex boxes and frusta (meshes/*.obj). -->")
    o.append('<robot name="dlr_hit2">')
    o.append('  <link name="palm">')
    for mesh in ("palm.obj", "palm_thumb_wedge.obj"):
        o.append('    <visual><geometry><mesh filename="meshes/%s"/></geometry></visual>' % mesh)
    for mesh in ("palm.obj", "palm_thumb_wedge.obj"):
        o.append('    <collision><geometry><mesh filename="meshes/%s"/></geometry></collision>' % mesh)
    o.append("  </link>")
    worst = 0.0
    for name, p, r in FINGERS:
        rot = nearest_rotation(r)
        roll, pitch, yaw = rpy_from_matrix(rot)
        back = matrix_from_rpy(roll, pitch, yaw)
        err = max(abs(back[i][j] - r[i][j]) for i in range(3) for j in range(3))
        worst = max(worst, err)
        print("%-6s rpy = (%.10f, %.10f, %.10f)  max |R(rpy) - R_doc| = %.2e" % (name, roll, pitch, yaw, err))
        assert err < 1e-6, name
        o.append("")
        o.append("  <!-- %s -->" % name)
        o.append('  <link name="%s_base"/>' % name)
        o.append('  <joint name="%s_base_joint" type="fixed">' % name)
        o.append('    <parent link="palm"/><child link="%s_base"/>' % name)
        o.append('    <origin xyz="%.8f %.8f %.8f" rpy="%.10f %.10f %.10f"/>' % (p + (roll, pitch, yaw)))
        o.append("  </joint>")
        chain = [
            ("abduction", "base", "abd_link", "0 0 0", "0 0 1", -ABD, ABD, None),
            ("proximal", "abd_link", "proximal", "0 0 0", "-1 0 0", 0.0, PROX, None),
            ("medial", "proximal", "medial", "0 0.055 0", "-1 0 0", 0.0, MED, None),
            ("distal", "medial", "distal", "0 0.025 0", "-1 0 0", 0.0, MED, "medial"),
        ]
        for (jn, parent, child, xyz, axis, lo, hi, mimic) in chain:
            o.append('  <joint name="%s_%s" type="revolute">' % (name, jn))
            o.append('    <parent link="%s_%s"/><child link="%s_%s"/>' % (name, parent, name, child))
            o.append('    <origin xyz="%s" rpy="0 0 0"/><axis xyz="%s"/>' % (xyz, axis))
            o.append('    <limit lower="%.10f" upper="%.10f" velocity="%.10f" effort="%.1f"/>' % (lo, hi, VEL, EFFORT))
            if mimic:
                o.append('    <mimic joint="%s_%s" multiplier="1" offset="0"/>' % (name, mimic))
            o.append("  </joint>")
            if child == "abd_link":
                o.append('  <link name="%s_abd_link"/>' % name)
            else:
                o.append('  <link name="%s_%s">' % (name, child))
                o.append('    <visual><geometry><mesh filename="meshes/%s.obj"/></geometry></visual>' % child)
                o.append('    <collision><geometry><mesh filename="meshes/%s.obj"/></geometry></collision>' % child)
                o.append("  </link>")
        o.append('  <joint name="%s_tip_joint" type="fixed">' % name)
        o.append('    <parent link="%s_distal"/><child link="%s_tip"/>' % (name, name))
        o.append('    <origin xyz="0 0.025 -0.007" rpy="0 0 0"/>')
        o.append("  </joint>")
        o.append('  <link name="%s_tip"/>' % name)
    o.append("</robot>")
    with open(os.path.join(HERE, "dlr_hit2.urdf"), "w") as f:
        f.write("\n".join(o) + "\n")
    print("worst rotation error %.2e" % worst)


if __name__ == "__main__":
    main()
