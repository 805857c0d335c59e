#!/usr/bin/env python3
"""Write the press reference scene as ASCII STL meshes (and an insertion region) for LIGGGHTS.

Standard library only.  SI units, axis z.

Scene (docs/peers.md; the reference scene, ARCHITECTURE.md §4):
  casing inner radius R, shaft radius r, square thread of pitch p whose axial thickness is
  p * thickness_deg / 360, thread tip at the casing radius, worm from z = 0 to z = L_worm,
  closing covers (annular discs r..R) at z = 0 and z = L_case.  Shaft and casing run from
  z = 0 to z = L_case (the shaft continues past the worm's end into the gap).

Thread geometry, worm frame (pressdem's ThreadSolid convention, geometry/thread_solid.hpp, with
start_angle 0, z_start 0, z_end = L_worm, end_face true); t = helix parameter:
  front face (the conveying side, faces +z): (rho cos(h t), rho sin(h t), c t)
  back face  (faces -z): the front face turned by the thickness angle = c t - ax, ax = axial thickness
  c = p / (2 pi), rho in [r, R], t in [0, T],  T = 2 pi L_worm / p  (six turns for 0.300 / 0.050)
  h = -1 (left hand, default) so that spinning the worm at +omega about +z moves the faces,
  and the material they push, toward +z;  h = +1 for a right-hand thread.
  The front face starts on the z = 0 cover at t = 0 and ends at z = L_worm at t = T; the back face is
  clipped at z = 0 (t >= ax / c; that end of the solid lies on the cover, so it has no face there).
  One small radial end face closes the solid at t = T, between back and front face.
  The tip land (rho = R) and the root (rho = r) coincide with casing and shaft and are not written.

Files written to --out (default .):
  press_thread.stl   front face + back face + end face
  press_shaft.stl    cylinder radius r, z 0..L_case
  press_casing.stl   cylinder radius R, z 0..L_case
  press_cover0.stl   annulus r..R at z = 0
  press_cover1.stl   annulus r..R at z = L_case
  press_insert_region.vtk  (unless --no-region) tetrahedral mesh (VTK legacy, ASCII) of the
                     set of ball-centre positions that keep a ball of radius --ball-radius at
                     least --margin clear of every wall; for LIGGGHTS `region ... mesh/tet`.
  press_scene.json   the parameters and element counts
"""
import argparse
import json
import math
import os
import sys


def tri_normal(a, b, c):
    ux, uy, uz = b[0] - a[0], b[1] - a[1], b[2] - a[2]
    vx, vy, vz = c[0] - a[0], c[1] - a[1], c[2] - a[2]
    nx, ny, nz = uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx
    n = math.sqrt(nx * nx + ny * ny + nz * nz)
    if n == 0.0:
        return None
    return (nx / n, ny / n, nz / n)


class Stl:
    def __init__(self, name):
        self.name = name
        self.tris = []

    def tri(self, a, b, c):
        if tri_normal(a, b, c) is not None:  # drop degenerate triangles
            self.tris.append((a, b, c))

    def quad(self, a, b, c, d):
        """Quad a-b-c-d (in order around its edge) as two triangles."""
        self.tri(a, b, c)
        self.tri(a, c, d)

    def write(self, path):
        with open(path, "w") as f:
            f.write("solid %s\n" % self.name)
            for a, b, c in self.tris:
                n = tri_normal(a, b, c)
                f.write(" facet normal %.9e %.9e %.9e\n  outer loop\n" % n)
                for v in (a, b, c):
                    f.write("   vertex %.9e %.9e %.9e\n" % v)
                f.write("  endloop\n endfacet\n")
            f.write("endsolid %s\n" % self.name)
        return len(self.tris)


def nseg(length, h):
    return max(1, int(math.ceil(length / h - 1e-9)))


def cylinder(name, radius, z0, z1, n_theta, n_z, inward):
    s = Stl(name)
    for k in range(n_z):
        za = z0 + (z1 - z0) * k / n_z
        zb = z0 + (z1 - z0) * (k + 1) / n_z
        for i in range(n_theta):
            ta = 2 * math.pi * i / n_theta
            tb = 2 * math.pi * (i + 1) / n_theta
            a = (radius * math.cos(ta), radius * math.sin(ta), za)
            b = (radius * math.cos(tb), radius * math.sin(tb), za)
            c = (radius * math.cos(tb), radius * math.sin(tb), zb)
            d = (radius * math.cos(ta), radius * math.sin(ta), zb)
            if inward:  # normal toward the axis (casing: the balls are inside)
                s.quad(a, d, c, b)
            else:
                s.quad(a, b, c, d)
    return s


def annulus(name, r_in, r_out, z, n_theta, n_r, normal_up):
    s = Stl(name)
    for j in range(n_r):
        ra = r_in + (r_out - r_in) * j / n_r
        rb = r_in + (r_out - r_in) * (j + 1) / n_r
        for i in range(n_theta):
            ta = 2 * math.pi * i / n_theta
            tb = 2 * math.pi * (i + 1) / n_theta
            a = (ra * math.cos(ta), ra * math.sin(ta), z)
            b = (rb * math.cos(ta), rb * math.sin(ta), z)
            c = (rb * math.cos(tb), rb * math.sin(tb), z)
            d = (ra * math.cos(tb), ra * math.sin(tb), z)
            if normal_up:
                s.quad(a, b, c, d)
            else:
                s.quad(a, d, c, b)
    return s


def thread(args):
    r, R, p, hand = args.shaft_radius, args.casing_radius, args.pitch, args.hand_sign
    c = p / (2 * math.pi)
    ax = p * args.thickness_deg / 360.0
    T = 2 * math.pi * args.worm_length / p
    n_r = args.n_radial
    h_t = math.radians(args.res_deg)
    s = Stl("thread")

    def pt(rho, t, dz):
        return (rho * math.cos(hand * t), rho * math.sin(hand * t), c * t + dz)

    def face(t0, t1, dz, up):
        n_t = nseg(t1 - t0, h_t)
        for i in range(n_t):
            ta, tb = t0 + (t1 - t0) * i / n_t, t0 + (t1 - t0) * (i + 1) / n_t
            for j in range(n_r):
                ra = r + (R - r) * j / n_r
                rb = r + (R - r) * (j + 1) / n_r
                if up:
                    s.quad(pt(ra, ta, dz), pt(rb, ta, dz), pt(rb, tb, dz), pt(ra, tb, dz))
                else:
                    s.quad(pt(ra, ta, dz), pt(ra, tb, dz), pt(rb, tb, dz), pt(rb, ta, dz))
        return n_t

    n_front = face(0.0, T, 0.0, up=True)          # front face, z = c t, t in [0, T]
    face(min(ax / c, T), T, -ax, up=False)        # back face, z = c t - ax, clipped at z = 0
    # end face at t = T: radial rectangle rho in [r, R], z from c T - ax to c T
    n_ax = max(1, nseg(ax, (R - r) / n_r))
    for j in range(n_r):
        ra = r + (R - r) * j / n_r
        rb = r + (R - r) * (j + 1) / n_r
        for k in range(n_ax):
            za, zb = -ax + ax * k / n_ax, -ax + ax * (k + 1) / n_ax
            s.quad(pt(ra, T, za), pt(rb, T, za), pt(rb, T, zb), pt(ra, T, zb))
    return s, T, ax, n_front


def insert_region(args, T, ax):
    """Tet mesh of admissible ball centres, built on helical coordinates (t, w):
    theta = hand * t, z = c t + w, w in [0, p): a one-to-one cover of the annulus.
    Columns [t_i, t_i+1] x [w_lo, w_hi] x [rho_lo, rho_hi], each a hexahedron split in 6 tets."""
    r, R, p, hand = args.shaft_radius, args.casing_radius, args.pitch, args.hand_sign
    c = p / (2 * math.pi)
    clr = args.ball_radius + args.margin
    rho_lo, rho_hi = r + clr, R - clr
    zlo, zhi = clr, args.case_length - clr
    if rho_hi <= rho_lo:
        sys.exit("make_press_stl: gap too narrow for the balls")
    # axial clearance from a helicoid face tilted by atan(c / rho), and angular end clearance
    a = clr * math.sqrt(1.0 + (c / rho_lo) ** 2)
    dt_end = clr / rho_lo
    t_min, t_max = -2 * math.pi, args.case_length / c
    n_t = nseg(t_max - t_min, math.radians(args.region_res_deg))

    def turn_present(tt):
        return -dt_end <= tt <= T + dt_end

    pts, tets, vol = [], [], 0.0

    def add_point(rho, t, w):
        pts.append((rho * math.cos(hand * t), rho * math.sin(hand * t), c * t + w))
        return len(pts) - 1

    def tet_vol(i0, i1, i2, i3):
        a0, a1, a2, a3 = pts[i0], pts[i1], pts[i2], pts[i3]
        u = [a1[k] - a0[k] for k in range(3)]
        v = [a2[k] - a0[k] for k in range(3)]
        w = [a3[k] - a0[k] for k in range(3)]
        return (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0])
                + u[2] * (v[0] * w[1] - v[1] * w[0])) / 6.0

    for i in range(n_t):
        ta = t_min + (t_max - t_min) * i / n_t
        tb = t_min + (t_max - t_min) * (i + 1) / n_t
        # the thread turns through this angle at parameters t (solid at w in [-ax, 0]) and t + 2 pi
        # (w in [p - ax, p]); conservative: excluded if present at either end of the column
        lo = a if (turn_present(ta) or turn_present(tb)) else 0.0
        hi = p - ax - a if (turn_present(ta + 2 * math.pi) or turn_present(tb + 2 * math.pi)) else p
        ends = []
        for t in (ta, tb):
            ends.append((max(lo, zlo - c * t), min(hi, zhi - c * t)))
        if any(e[1] - e[0] <= 1e-9 for e in ends):
            continue
        v = []
        for rho in (rho_lo, rho_hi):
            for (t, (wl, wh)) in zip((ta, tb), ends):
                v.append(add_point(rho, t, wl))
                v.append(add_point(rho, t, wh))
        # v: rho_lo (ta,wl),(ta,wh),(tb,wl),(tb,wh), then the same at rho_hi;
        # hex corners: bottom quad (rho_lo) 0-3 in cyclic order, top quad (rho_hi) 4-7 above them
        h = [v[0], v[2], v[3], v[1], v[4], v[6], v[7], v[5]]
        for q in ((0, 1, 2, 6), (0, 2, 3, 6), (0, 3, 7, 6), (0, 7, 4, 6), (0, 4, 5, 6), (0, 5, 1, 6)):
            tt = [h[k] for k in q]
            vv = tet_vol(*tt)
            if abs(vv) < 1e-18:
                continue
            if vv < 0:
                tt[0], tt[3] = tt[3], tt[0]
            tets.append(tt)
            vol += abs(vv)
    return pts, tets, vol


def write_vtk(path, pts, tets):
    with open(path, "w") as f:
        f.write("# vtk DataFile Version 2.0\npress insertion region (ball centres)\nASCII\n")
        f.write("DATASET UNSTRUCTURED_GRID\nPOINTS %d float\n" % len(pts))
        for q in pts:
            f.write("%.9e %.9e %.9e\n" % q)
        f.write("CELLS %d %d\n" % (len(tets), 5 * len(tets)))
        for t in tets:
            f.write("4 %d %d %d %d\n" % tuple(t))
        f.write("CELL_TYPES %d\n" % len(tets))
        f.write("10\n" * len(tets))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=".", help="output folder")
    ap.add_argument("--casing-radius", type=float, default=0.030)
    ap.add_argument("--shaft-radius", type=float, default=0.015)
    ap.add_argument("--pitch", type=float, default=0.050)
    ap.add_argument("--thickness-deg", type=float, default=90.0, help="thread thickness angle (90 = pitch/4)")
    ap.add_argument("--worm-length", type=float, default=0.300)
    ap.add_argument("--case-length", type=float, default=0.350, help="z of the far cover")
    ap.add_argument("--hand", choices=("left", "right"), default="left",
                    help="left: +z spin conveys toward +z (default)")
    ap.add_argument("--res-deg", type=float, default=3.0, help="angular resolution of all meshes (deg)")
    ap.add_argument("--n-radial", type=int, default=4, help="radial segments of thread faces and covers")
    ap.add_argument("--dz", type=float, default=0.005, help="axial element length of shaft and casing (m)")
    ap.add_argument("--ball-radius", type=float, default=0.001, help="for the insertion region")
    ap.add_argument("--margin", type=float, default=0.0002, help="extra wall clearance of inserted balls (m)")
    ap.add_argument("--region-res-deg", type=float, default=6.0, help="angular step of the insertion region")
    ap.add_argument("--no-region", action="store_true", help="do not write press_insert_region.vtk")
    args = ap.parse_args()
    args.hand_sign = -1 if args.hand == "left" else 1
    if not (0.0 < args.thickness_deg < 360.0):
        sys.exit("make_press_stl: thickness angle must be in (0, 360)")
    os.makedirs(args.out, exist_ok=True)

    n_theta = nseg(2 * math.pi, math.radians(args.res_deg))
    L = args.case_length
    counts = {}
    th, T, ax, n_t = thread(args)
    counts["press_thread.stl"] = th.write(os.path.join(args.out, "press_thread.stl"))
    counts["press_shaft.stl"] = cylinder("shaft", args.shaft_radius, 0.0, L, n_theta, nseg(L, args.dz),
                                         inward=False).write(os.path.join(args.out, "press_shaft.stl"))
    counts["press_casing.stl"] = cylinder("casing", args.casing_radius, 0.0, L, n_theta, nseg(L, args.dz),
                                          inward=True).write(os.path.join(args.out, "press_casing.stl"))
    counts["press_cover0.stl"] = annulus("cover0", args.shaft_radius, args.casing_radius, 0.0, n_theta,
                                         args.n_radial, normal_up=True).write(
        os.path.join(args.out, "press_cover0.stl"))
    counts["press_cover1.stl"] = annulus("cover1", args.shaft_radius, args.casing_radius, L, n_theta,
                                         args.n_radial, normal_up=False).write(
        os.path.join(args.out, "press_cover1.stl"))
    info = {
        "casing_radius": args.casing_radius, "shaft_radius": args.shaft_radius, "pitch": args.pitch,
        "thickness_deg": args.thickness_deg, "axial_thickness": ax, "worm_length": args.worm_length,
        "case_length": L, "hand": args.hand, "thread_t_end_rad": T, "thread_turns": T / (2 * math.pi),
        "res_deg": args.res_deg, "n_theta": n_theta, "n_radial": args.n_radial, "dz": args.dz,
        "thread_steps": n_t, "triangles": counts,
    }
    annulus_vol = math.pi * (args.casing_radius ** 2 - args.shaft_radius ** 2)
    info["free_volume_m3"] = annulus_vol * (L - args.worm_length * args.thickness_deg / 360.0)
    if not args.no_region:
        pts, tets, vol = insert_region(args, T, ax)
        write_vtk(os.path.join(args.out, "press_insert_region.vtk"), pts, tets)
        info["insert_region"] = {"file": "press_insert_region.vtk", "tets": len(tets), "volume_m3": vol,
                                 "ball_radius": args.ball_radius, "margin": args.margin}
    with open(os.path.join(args.out, "press_scene.json"), "w") as f:
        json.dump(info, f, indent=1)
    print(json.dumps(info))


if __name__ == "__main__":
    main()
