#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets into fuzz/corpus/<target>/ (committed; rerun after
changing a layout). Small valid inputs of every variant each reader accepts, and a few that the
planner can grasp, so the fuzzers start deep inside the code instead of at the first header line.

  python3 fuzz/make_seeds.py
"""
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def out(target, name, data):
    d = os.path.join(HERE, "corpus", target)
    os.makedirs(d, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def sphere(n=42, radius=0.05):
    """Fibonacci points of a sphere with their outward normals."""
    pts, nrm = [], []
    golden = math.pi * (3 - math.sqrt(5))
    for i in range(n):
        z = 1 - 2 * (i + 0.5) / n
        r = math.sqrt(1 - z * z)
        a = golden * i
        v = (r * math.cos(a), r * math.sin(a), z)
        nrm.append(v)
        pts.append(tuple(radius * c for c in v))
    return pts, nrm


def icosahedron(radius=0.05):
    t = (1 + math.sqrt(5)) / 2
    v = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t),
         (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    s = radius / math.sqrt(1 + t * t)
    v = [tuple(round(s * c, 6) for c in p) for p in v]
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
         (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
         (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    return v, f


def fmt(x):
    return "%.6g" % x


# ---------------------------------------------------------------- PCD
def pcd_header(fields, sizes, types, counts, width, height, data, viewpoint="0 0 0 1 0 0 0",
               old=False):
    h = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
    h += "FIELDS %s\nSIZE %s\nTYPE %s\n" % (fields, sizes, types)
    if not old:
        h += "COUNT %s\n" % counts
    h += "WIDTH %d\nHEIGHT %d\n" % (width, height)
    if not old:
        h += "VIEWPOINT %s\n" % viewpoint
    h += "POINTS %d\nDATA %s\n" % (width * height, data)
    return h


def lzf(data):
    """A small greedy liblzf-compatible compressor (literal runs and back references)."""
    out, lit, i = bytearray(), bytearray(), 0

    def flush():
        nonlocal lit
        while lit:
            chunk, lit = lit[:32], lit[32:]
            out.append(len(chunk) - 1)
            out.extend(chunk)

    while i < len(data):
        best_len, best_off = 0, 0
        for j in range(max(0, i - 8191), i):
            k = 0
            while i + k < len(data) and data[j + k] == data[i + k] and k < 264:
                k += 1
            if k > best_len:
                best_len, best_off = k, i - j
        if best_len >= 3:
            flush()
            code, off = best_len - 2, best_off - 1
            if code < 7:
                out.append((code << 5) | (off >> 8))
            else:
                out.append((7 << 5) | (off >> 8))
                out.append(code - 7)
            out.append(off & 0xFF)
            i += best_len
        else:
            lit.append(data[i])
            i += 1
    flush()
    return bytes(out)


def pcd_seeds():
    pts, nrm = sphere()
    n = len(pts)
    rows = "".join("%s %s %s %s %s %s\n" % tuple(map(fmt, p + q)) for p, q in zip(pts, nrm))
    out("fuzz_load_pcd", "ascii_normals.pcd",
        pcd_header("x y z normal_x normal_y normal_z", "4 4 4 4 4 4", "F F F F F F",
                   "1 1 1 1 1 1", n, 1, "ascii") + rows)
    rows = "".join("%s %s %s\n" % tuple(map(fmt, p)) for p in pts)
    out("fuzz_load_pcd", "ascii_old_header.pcd",
        pcd_header("x y z", "4 4 4", "F F F", "", n, 1, "ascii", old=True) + rows)
    # Organised 6 x 7 with NaN points and a sensor outside the cloud, an rgb field.
    rows = ""
    for i, p in enumerate(pts):
        q = ("nan", "nan", "nan") if i % 9 == 4 else tuple(map(fmt, p))
        rows += "%s %s %s 4.2108e+06\n" % q
    out("fuzz_load_pcd", "ascii_organised_nan.pcd",
        pcd_header("x y z rgb", "4 4 4 4", "F F F F", "1 1 1 1", 6, 7, "ascii",
                   viewpoint="0 0 -0.5 1 0 0 0") + rows)
    body = b"".join(struct.pack("<6f", *(p + q)) for p, q in zip(pts, nrm))
    out("fuzz_load_pcd", "binary_normals.pcd",
        pcd_header("x y z normal_x normal_y normal_z", "4 4 4 4 4 4", "F F F F F F",
                   "1 1 1 1 1 1", n, 1, "binary").encode() + body)
    body = b"".join(struct.pack("<3dI2H", *p, 0xFF8040, 7, 9) for p in pts)
    out("fuzz_load_pcd", "binary_double_extra.pcd",
        pcd_header("x y z rgb pad", "8 8 8 4 2", "F F F U U", "1 1 1 1 2", n, 1,
                   "binary").encode() + body)
    columns = [[p[k] for p in pts] for k in range(3)] + [[q[k] for q in nrm] for k in range(3)]
    raw = b"".join(struct.pack("<%df" % n, *c) for c in columns)
    comp = lzf(raw)
    out("fuzz_load_pcd", "binary_compressed.pcd",
        pcd_header("x y z normal_x normal_y normal_z", "4 4 4 4 4 4", "F F F F F F",
                   "1 1 1 1 1 1", n, 1, "binary_compressed").encode() +
        struct.pack("<II", len(comp), len(raw)) + comp)
    # Repetitive data: long back references.
    raw = struct.pack("<f", 0.01) * (3 * 40)
    comp = lzf(raw)
    out("fuzz_load_pcd", "binary_compressed_runs.pcd",
        pcd_header("x y z", "4 4 4", "F F F", "1 1 1", 40, 1, "binary_compressed").encode() +
        struct.pack("<II", len(comp), len(raw)) + comp)


# ---------------------------------------------------------------- PLY
def ply_seeds():
    v, f = icosahedron()
    h = ("ply\nformat ascii 1.0\ncomment icosahedron\nelement vertex %d\nproperty float x\n"
         "property float y\nproperty float z\nelement face %d\n"
         "property list uchar int vertex_indices\nend_header\n" % (len(v), len(f)))
    body = "".join("%s %s %s\n" % tuple(map(fmt, p)) for p in v)
    body += "".join("3 %d %d %d\n" % t for t in f)
    out("fuzz_load_ply", "ascii_faces.ply", h + body)
    pts, nrm = sphere()
    h = ("ply\nformat ascii 1.0\nelement vertex %d\nproperty double x\nproperty double y\n"
         "property double z\nproperty float nx\nproperty float ny\nproperty float nz\n"
         "property uchar red\nend_header\n" % len(pts))
    body = "".join("%s %s %s %s %s %s 200\n" % tuple(map(fmt, p + q)) for p, q in zip(pts, nrm))
    out("fuzz_load_ply", "ascii_normals.ply", h + body)
    h = ("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty float x\n"
         "property float y\nproperty float z\nelement face %d\n"
         "property list uchar int vertex_indices\nend_header\n" % (len(v), len(f)))
    body = b"".join(struct.pack("<3f", *p) for p in v)
    body += b"".join(struct.pack("<B3i", 3, *t) for t in f)
    out("fuzz_load_ply", "binary_le_faces.ply", h.encode() + body)
    h = ("ply\nformat binary_big_endian 1.0\nelement face %d\n"
         "property list uchar uint vertex_index\nelement vertex %d\nproperty double x\n"
         "property double y\nproperty double z\nproperty double nx\nproperty double ny\n"
         "property double nz\nend_header\n" % (len(f), len(v)))
    body = b"".join(struct.pack(">B3I", 3, *t) for t in f)
    body += b"".join(struct.pack(">6d", *p, *(c / 0.05 for c in p)) for p in v)
    out("fuzz_load_ply", "binary_be_faces_first.ply", h.encode() + body)
    h = ("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty short x\n"
         "property short y\nproperty short z\nproperty list ushort char extra\nend_header\n"
         % len(pts))
    body = b"".join(struct.pack("<3hH2b", *(int(c * 1e5) for c in p), 2, 1, -1) for p in pts)
    out("fuzz_load_ply", "binary_int_list_in_vertex.ply", h.encode() + body)


# ---------------------------------------------------------------- OBJ
def obj_seeds():
    v, f = icosahedron()
    s = "# icosahedron\no ico\n" + "".join("v %s %s %s\n" % tuple(map(fmt, p)) for p in v)
    s += "".join("f %d %d %d\n" % tuple(i + 1 for i in t) for t in f)
    out("fuzz_load_obj", "faces.obj", s)
    s = "".join("v %s %s %s\n" % tuple(map(fmt, p)) for p in v)
    s += "".join("vn %s %s %s\n" % tuple(fmt(c / 0.05) for c in p) for p in v)
    s += "vt 0.5 0.5\nusemtl none\ns off\n"
    for k, t in enumerate(f):
        a, b, c = (i + 1 for i in t)
        if k % 4 == 0:
            s += "f %d//%d %d//%d %d//%d\n" % (a, a, b, b, c, c)
        elif k % 4 == 1:
            s += "f %d/1/%d %d/1/%d %d/1/%d\n" % (a, a, b, b, c, c)
        elif k % 4 == 2:
            s += "f %d/1 %d/1 %d/1\n" % (a, b, c)
        else:
            s += "f %d %d %d\n" % (a - 13, b - 13, c - 13)  # negative: relative to the end
    out("fuzz_load_obj", "normals_all_face_forms.obj", s)
    pts, _ = sphere()
    out("fuzz_load_obj", "points_only.obj",
        "".join("v %s %s %s\n" % tuple(map(fmt, p)) for p in pts))
    # A quad and a pentagon (fan triangulation).
    s = ("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 1.5 0\nv 0.5 0.5 1\n"
         "f 1 2 3 4\nf 4 3 5\nf 1 2 6\nf 2 3 6\nf 3 5 4 6\nf 4 1 6\n")
    out("fuzz_load_obj", "polygons.obj", s)


# ---------------------------------------------------------------- STL
def normal(a, b, c):
    u = [b[k] - a[k] for k in range(3)]
    w = [c[k] - a[k] for k in range(3)]
    n = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]]
    length = math.sqrt(sum(x * x for x in n)) or 1
    return [x / length for x in n]


def stl_seeds():
    v, f = icosahedron()
    s = "solid ico\n"
    for t in f:
        a, b, c = (v[i] for i in t)
        s += "  facet normal %s %s %s\n    outer loop\n" % tuple(map(fmt, normal(a, b, c)))
        for p in (a, b, c):
            s += "      vertex %s %s %s\n" % tuple(map(fmt, p))
        s += "    endloop\n  endfacet\n"
    s += "endsolid ico\n"
    out("fuzz_load_stl", "ascii.stl", s)
    body = b"".join(struct.pack("<12fH", *normal(*(v[i] for i in t)), *v[t[0]], *v[t[1]],
                                *v[t[2]], 0) for t in f)
    out("fuzz_load_stl", "binary.stl",
        b"binary icosahedron".ljust(80, b" ") + struct.pack("<I", len(f)) + body)
    # A binary file whose header starts with "solid" (recognised by its size).
    out("fuzz_load_stl", "binary_solid_header.stl",
        b"solid but binary".ljust(80, b"\0") + struct.pack("<I", len(f)) + body)


# ---------------------------------------------------------------- OFF
def off_seeds():
    v, f = icosahedron()
    s = "OFF\n# icosahedron\n%d %d 0\n" % (len(v), len(f))
    s += "".join("%s %s %s\n" % tuple(map(fmt, p)) for p in v)
    s += "".join("3 %d %d %d 255 0 0\n" % t for t in f)
    out("fuzz_load_off", "faces.off", s)
    pts, nrm = sphere()
    s = "NOFF %d 0 0\n" % len(pts)
    s += "".join("%s %s %s %s %s %s\n" % tuple(map(fmt, p + q)) for p, q in zip(pts, nrm))
    out("fuzz_load_off", "noff_points.off", s)
    s = "OFF\n6 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 1\n0.5 0.5 -1\n4 0 1 2 3\n3 0 1 4\n"
    out("fuzz_load_off", "polygons.off", s)


# ---------------------------------------------------------------- XYZ
def xyz_seeds():
    pts, nrm = sphere()
    out("fuzz_load_xyz", "six_columns.xyz",
        "# x y z nx ny nz\n" + "".join("%s %s %s %s %s %s\n" % tuple(map(fmt, p + q))
                                       for p, q in zip(pts, nrm)))
    out("fuzz_load_xyz", "three_columns_commas.xyz",
        "".join("%s,%s,%s\r\n" % tuple(map(fmt, p)) for p in pts))
    out("fuzz_load_xyz", "nan_inf.xyz",
        "".join("%s\t%s\t%s\n" % (("nan", "inf", "-inf") if i % 7 == 3 else tuple(map(fmt, p)))
                for i, p in enumerate(pts)))


# ---------------------------------------------------------------- PointCloud2
FLOAT32, FLOAT64, UINT32 = 7, 8, 6


def cloud(width, height, point_step, row_step, fields, data, big=False, dense=True):
    b = struct.pack("<BIIII", (1 if big else 0) | (2 if dense else 0), height, width, point_step,
                    row_step)
    b += struct.pack("<B", len(fields))
    for name, offset, datatype, count in fields:
        b += struct.pack("<B", len(name)) + name.encode() + struct.pack("<IBI", offset, datatype,
                                                                        count)
    return b + data


def cloud_seeds():
    pts, nrm = sphere()
    n = len(pts)
    names = ["x", "y", "z", "normal_x", "normal_y", "normal_z"]
    f6 = [(names[k], 4 * k, FLOAT32, 1) for k in range(6)]
    data = b"".join(struct.pack("<6f", *(p + q)) for p, q in zip(pts, nrm))
    out("fuzz_cloud", "normals_float32.bin", cloud(n, 1, 24, 24 * n, f6, data))
    data = b"".join(struct.pack("<3f", *p) for p in pts)
    out("fuzz_cloud", "xyz_estimated.bin", cloud(n, 1, 12, 12 * n, f6[:3], data))
    # FLOAT64, big-endian, an rgb field, 4 bytes of point padding and 8 of row padding.
    f = [(names[k], 8 * k, FLOAT64, 1) for k in range(6)] + [("rgb", 48, UINT32, 1)]
    row = b"".join(struct.pack(">6dI4x", *(p + q), 0x00FF00) for p, q in zip(pts[:21], nrm[:21]))
    row2 = b"".join(struct.pack(">6dI4x", *(p + q), 0x00FF00) for p, q in zip(pts[21:], nrm[21:]))
    out("fuzz_cloud", "float64_bigendian_organised.bin",
        cloud(21, 2, 56, 56 * 21 + 8, f, row + b"\0" * 8 + row2 + b"\0" * 8, big=True))
    # Organised 6 x 7 with NaN points, fields in another order, count 0.
    nan = float("nan")
    data = b""
    for i, p in enumerate(pts):
        q = (nan, nan, nan) if i % 5 == 2 else p
        data += struct.pack("<3f", q[2], q[0], q[1])
    f = [("z", 0, FLOAT32, 0), ("x", 4, FLOAT32, 1), ("y", 8, FLOAT32, 1)]
    out("fuzz_cloud", "organised_nan.bin", cloud(6, 7, 12, 72, f, data, dense=False))
    # Sizes that lie.
    out("fuzz_cloud", "lying_row_step.bin", cloud(n, 1, 24, 10, f6, data[:100]))
    out("fuzz_cloud", "huge_sizes.bin", cloud(0xFFFFFFFF, 0xFFFFFFFF, 24, 0xFFFFFFFF, f6, b"x"))


# ---------------------------------------------------------------- planner
def planner(fingers=4, edges=3, mu=0, flags=0, grasps=1, iterations=64, alpha=128, threshold=0,
            nbpoints=100, seed=1, scale=9, offset=0, distance=0, points=b""):
    edge_byte = edges - 3 if 3 <= edges <= 8 else 128 + edges - 2
    header = bytes([fingers - 3, edge_byte, mu, flags, grasps - 1, iterations - 1, alpha,
                    threshold, nbpoints - 1, seed, scale, offset, distance])
    return header + points


def sphere_points(n=48, tag=3):
    b = b""
    for i in range(n):
        z = int(255 * (i + 0.5) / n)
        theta = (i * 97) % 256
        b += bytes([tag, theta, z])
    return b


def planner_seeds():
    out("fuzz_planner", "sphere.bin", planner(points=sphere_points()))
    out("fuzz_planner", "tiny_1e-9.bin", planner(scale=0, points=sphere_points()))
    out("fuzz_planner", "huge_1e9_offset.bin",
        planner(scale=18, offset=128 + 18, points=sphere_points()))
    out("fuzz_planner", "many_edges.bin", planner(edges=129, grasps=2, points=sphere_points()))
    out("fuzz_planner", "eight_fingers_low_mu.bin",
        planner(fingers=8, mu=6, flags=2, points=sphere_points(64)))
    out("fuzz_planner", "classic_region_distance.bin",
        planner(flags=1 | 8 | 32, distance=40, points=sphere_points()))
    out("fuzz_planner", "mu_limit_threshold.bin",
        planner(mu=10, threshold=200, alpha=0, points=sphere_points()))
    # Coplanar (tag bit 2), collinear (bit 3), duplicates (tag 1), no one-sided check.
    out("fuzz_planner", "coplanar_ring.bin", planner(flags=4, points=sphere_points(32, 3 | 4)))
    out("fuzz_planner", "collinear.bin", planner(points=sphere_points(24, 3 | 8)))
    dup = sphere_points(20) + b"".join(bytes([1, k, k]) for k in range(20))
    out("fuzz_planner", "duplicates.bin", planner(grasps=3, points=dup))
    # Quantised points (tag 0) of a cube's corners and faces, one zero normal, raw doubles.
    cube = b""
    for x in (-127, 127):
        for y in (-127, 127):
            for z in (-127, 127):
                cube += struct.pack("<B6b", 0, x, y, z, x // 2, y // 2, z // 2)
    cube += struct.pack("<B6b", 0, 0, 0, 127, 0, 0, 0)
    out("fuzz_planner", "cube_zero_normal.bin", planner(points=cube))
    raw = b"".join(struct.pack("<B6d", 2, *p, *q) for p, q in zip(*sphere(12)))
    raw += struct.pack("<B6d", 2, float("nan"), 0, 0, 1, 0, 0)
    out("fuzz_planner", "raw_doubles_nan.bin", planner(points=raw))
    out("fuzz_planner", "raw_doubles.bin", planner(points=raw[:-49]))


if __name__ == "__main__":
    pcd_seeds()
    ply_seeds()
    obj_seeds()
    stl_seeds()
    off_seeds()
    xyz_seeds()
    cloud_seeds()
    planner_seeds()
