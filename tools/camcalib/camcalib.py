#!/usr/bin/env python3
"""camcalib.py - a robot's camera calibration by least squares on the field lines (issue 28).

    camcalib.py fit --features FRAMES --out CALIB      the fit; writes the calibration file
                                                       (common/camcalib_file.h) and a report
    camcalib.py check-model --reference PROJ --truth TRUTH
                                                       this file's camera model against the
                                                       simulator's chain (camcalib project/truth)
    camcalib.py table --dir DIR --robots 0 1 ...       hidden against estimated, markdown

The frames (tools/camcalib/main.c): the robot standing at known field poses, the head at known
joint angles (as read), and per frame the midpoints of chords across the white field lines. The
model is the camera of firmware/vision/cam.h in double precision (written here from that
header's definition, checked against host_sim/camchain.c by check-model): the kinematic chain
with the joints read less their offsets and the mounting after the chain's last offset, a pinhole.
The field model is firmware/field/field_2004.c's centre lines: seven straight lines and the
centre circle (a 72-gon: its chords are within 0.3 mm of the circle). Each feature's residual is
its image distance (px) to the nearest projected centre line, so the cost is in pixels,
where the features' errors are alike at every range.

Observability (cam.h's chain): a nod offset is exactly a mounting pitch plus a displacement. The
reading less the offset, Ry(-(nod - o)) = Ry(-nod) Ry(o), and Ry(o) T(L) = T(Ry(o) L) Ry(o) with
L the nod joint's lever to the camera: the same camera for every head angle. So the fit holds
the nod offset at 0 and the mounting takes it (pitch + o, displacement Ry(o)(L + m) - L): the
file's camera is the robot's camera, its nod offset is not the robot's. The tilt offset turns the
camera about the neck's axis, which the pan turns against the camera's axes (at pan 0 it is the
mounting's pitch again, about another point): the poses pan to +-45 deg. The pan offset turns it
about the pan axis, which the nod tilts against the camera's up axis (at nod 0 it is the
mounting's yaw): the poses nod to 30 and 40 deg. The fit reports the correlations left.
"""
import argparse
import math
import sys

import numpy as np
from scipy.optimize import least_squares

# firmware/vision/cam.h: image, focal lengths, chain offsets (mm).
W, H = 208, 160
CX, CY = (W - 1) / 2.0, (H - 1) / 2.0
FX = (W / 2.0) / math.tan(math.radians(56.9 / 2.0))
FY = (H / 2.0) / math.tan(math.radians(45.2 / 2.0))
NECK = (67.5, 0.0, 19.5)
NOD = (0.0, 0.0, 80.0)
LENS = (81.06, 0.0, -14.6)

# firmware/field/field_2004.c
L2, W2, BOX_X, BOX_Y, CIRCLE_R = 2100.0, 1350.0, 2100.0 - 650.0, 650.0, 300.0
LINES = [((0, -W2), (0, W2)),
         ((-L2, BOX_Y), (-BOX_X, BOX_Y)), ((-BOX_X, BOX_Y), (-BOX_X, -BOX_Y)), ((-BOX_X, -BOX_Y), (-L2, -BOX_Y)),
         ((L2, BOX_Y), (BOX_X, BOX_Y)), ((BOX_X, BOX_Y), (BOX_X, -BOX_Y)), ((BOX_X, -BOX_Y), (L2, -BOX_Y))]
CIRCLE_N = 72

KEYS = ["tilt_offset_deg", "pan_offset_deg", "nod_offset_deg", "mount_roll_deg", "mount_pitch_deg",
        "mount_yaw_deg", "mount_fwd_mm", "mount_left_mm", "mount_up_mm"]
FIT = [0, 1, 3, 4, 5, 6, 7, 8]  # the nod offset is held at 0 (see the docstring)

NEAR_MM = 50.0       # segments are clipped to this far in front of the camera
FIELD_MARGIN = 150.0  # features whose ground point is this near a wall are left out (walls are white)
RANGE_MM = 2500.0     # and those farther than this (a line a few px wide: its chord is noisy)
GATE_PX = 3.0         # after the first fit, features farther than this from every line are outliers


def segments():
    seg = [(a[0], a[1], b[0], b[1]) for a, b in LINES]
    t = np.linspace(0, 2 * math.pi, CIRCLE_N + 1)
    for k in range(CIRCLE_N):
        seg.append((CIRCLE_R * math.cos(t[k]), CIRCLE_R * math.sin(t[k]),
                    CIRCLE_R * math.cos(t[k + 1]), CIRCLE_R * math.sin(t[k + 1])))
    return np.array(seg, dtype=float)


def rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def camera(frame, cal):
    """World <- camera rotation and the camera's centre (mm) for a frame and a calibration (the
    nine values in KEYS' order and units)."""
    x, y, th, h, pitch, tilt, pan, nod = frame
    d = math.radians
    r = rz(d(th))
    t = np.array([x, y, 0.0]) + r @ np.array([0, 0, h])
    r = r @ ry(d(pitch))
    t = t + r @ np.array(NECK)
    r = r @ ry(-d(tilt - cal[0])) @ rz(d(pan - cal[1]))
    t = t + r @ np.array(NOD)
    r = r @ ry(-d(nod - cal[2]))
    t = t + r @ np.array(LENS)
    t = t + r @ np.array(cal[6:9])
    r = r @ rz(d(cal[5])) @ ry(d(cal[4])) @ rx(d(cal[3]))
    return r, t


def to_cam(r, t, p):
    return (p - t) @ r  # rows: camera-frame coordinates (r^T (p - t))


def project(r, t, p):
    c = to_cam(r, t, p)
    return np.stack([CX - FX * c[:, 1] / c[:, 0], CY - FY * c[:, 2] / c[:, 0]], axis=1), c[:, 0]


def ground(r, t, px):
    """Ground points (z = 0) of pixels; NaN where the ray does not go down."""
    d = np.stack([np.ones(len(px)), -(px[:, 0] - CX) / FX, -(px[:, 1] - CY) / FY], axis=1) @ r.T
    s = np.where(d[:, 2] < -1e-9, -t[2] / np.where(d[:, 2] < -1e-9, d[:, 2], -1.0), np.nan)
    return t[None, :2] + s[:, None] * d[:, :2]


def image_segments(r, t, seg):
    """The field's centre lines in the image, clipped to NEAR_MM in front; NaN where behind."""
    a = np.column_stack([seg[:, 0], seg[:, 1], np.zeros(len(seg))])
    b = np.column_stack([seg[:, 2], seg[:, 3], np.zeros(len(seg))])
    ca, cb = to_cam(r, t, a), to_cam(r, t, b)
    za, zb = ca[:, 0], cb[:, 0]
    behind = (za < NEAR_MM) & (zb < NEAR_MM)
    f = np.clip((NEAR_MM - za) / np.where(zb != za, zb - za, 1.0), 0.0, 1.0)
    ca2 = np.where((za < NEAR_MM)[:, None], ca + f[:, None] * (cb - ca), ca)
    f2 = np.clip((NEAR_MM - zb) / np.where(za != zb, za - zb, 1.0), 0.0, 1.0)
    cb2 = np.where((zb < NEAR_MM)[:, None], cb + f2[:, None] * (ca - cb), cb)
    pa = np.stack([CX - FX * ca2[:, 1] / ca2[:, 0], CY - FY * ca2[:, 2] / ca2[:, 0]], axis=1)
    pb = np.stack([CX - FX * cb2[:, 1] / cb2[:, 0], CY - FY * cb2[:, 2] / cb2[:, 0]], axis=1)
    pa[behind] = np.nan
    pb[behind] = np.nan
    return pa, pb


def line_dist(p, pa, pb):
    """Each point's distance to the nearest of the segments (pa -> pb)."""
    ab = pb - pa
    ap = p[:, None, :] - pa[None, :, :]
    l2 = np.maximum((ab ** 2).sum(axis=1), 1e-12)
    u = np.clip((ap * ab[None]).sum(axis=2) / l2[None], 0.0, 1.0)
    foot = pa[None] + u[:, :, None] * ab[None]
    d = np.hypot(p[:, None, 0] - foot[:, :, 0], p[:, None, 1] - foot[:, :, 1])
    d = np.where(np.isnan(d), np.inf, d)
    # Unsigned: a sign (the side of the line) would flip where the nearest segment changes
    # (at a line's end, between two lines), and the finite differences would see a jump there.
    return np.min(d, axis=1)


def load_frames(path):
    frames, pts = [], []
    with open(path) as fp:
        for line in fp:
            w = line.split()
            if not w or w[0].startswith("#"):
                continue
            if w[0] == "F":
                frames.append(tuple(float(v) for v in w[2:10]))
                pts.append([])
            elif w[0] in ("P", "Q"):
                pts[-1].append(tuple(float(v) for v in w[1:]))
    return frames, [np.array(p, dtype=float).reshape(-1, 2 if not p or len(p[0]) == 2 else 5) for p in pts]


def full(x):
    cal = np.zeros(9)
    cal[FIT] = x
    return cal


class Problem:
    def __init__(self, frames, pts):
        seg = segments()
        self.frames, self.pts, self.segs = [], [], []
        zero = np.zeros(9)
        for fr, p in zip(frames, pts):
            if len(p) == 0:
                continue
            r, t = camera(fr, zero)
            g = ground(r, t, p)
            keep = (np.abs(g[:, 0]) < L2 - FIELD_MARGIN) & (np.abs(g[:, 1]) < W2 - FIELD_MARGIN) & \
                   (np.hypot(g[:, 0] - t[0], g[:, 1] - t[1]) < RANGE_MM)
            if keep.sum() < 10:
                continue
            # The lines near the view (nominal camera, 40 px around the image): the rest never
            # come nearest.
            pa, pb = image_segments(r, t, seg)
            lo = np.minimum(pa, pb)
            hi = np.maximum(pa, pb)
            near = ~np.isnan(lo[:, 0]) & (hi[:, 0] > -40) & (lo[:, 0] < W + 40) & (hi[:, 1] > -40) & \
                (lo[:, 1] < H + 40)
            if not near.any():
                continue
            self.frames.append(fr)
            self.pts.append(p[keep])
            self.segs.append(seg[near])
        self.mask = [np.ones(len(p), dtype=bool) for p in self.pts]

    def residuals(self, x):
        cal = full(x)
        out = []
        for fr, p, s, m in zip(self.frames, self.pts, self.segs, self.mask):
            r, t = camera(fr, cal)
            pa, pb = image_segments(r, t, s)
            out.append(line_dist(p[m], pa, pb))
        return np.concatenate(out)

    def gate(self, x, px):
        cal = full(x)
        for i, (fr, p, s) in enumerate(zip(self.frames, self.pts, self.segs)):
            r, t = camera(fr, cal)
            pa, pb = image_segments(r, t, s)
            self.mask[i] = np.abs(line_dist(p, pa, pb)) < px


def fit(args):
    frames, pts = load_frames(args.features)
    pr = Problem(frames, pts)
    n_all = sum(len(p) for p in pr.pts)
    if len(pr.frames) < 6 or n_all < 500:
        sys.exit(f"camcalib.py: {args.features}: {len(pr.frames)} frames and {n_all} features in view: too few")
    x0 = np.zeros(len(FIT))
    # First a robust fit from the nominal camera (a feature may start nearest the wrong line),
    # then the features within GATE_PX of a line, plain least squares.
    s1 = least_squares(pr.residuals, x0, loss="soft_l1", f_scale=1.0, x_scale=1.0)
    pr.gate(s1.x, GATE_PX)
    s2 = least_squares(pr.residuals, s1.x, x_scale=1.0)
    pr.gate(s2.x, GATE_PX)
    sol = least_squares(pr.residuals, s2.x, x_scale=1.0)
    res = sol.fun
    n, k = len(res), len(FIT)
    rms = math.sqrt(float(np.mean(res ** 2)))
    med = float(np.median(np.abs(res)))
    r0 = Problem(frames, pts).residuals(x0)
    rms0 = math.sqrt(float(np.mean(np.minimum(np.abs(r0), 10.0) ** 2)))
    # Standard errors from the Jacobian at the solution (s^2 (J^T J)^-1). The features of a frame
    # are not independent (row and column chords share pixels, a frame's segmentation errors
    # are alike), so these are lower bounds; the simulator's checks measure the real error.
    jtj = sol.jac.T @ sol.jac
    cov = np.linalg.inv(jtj) * (res @ res) / max(1, n - k)
    se = np.sqrt(np.diag(cov))
    corr = cov / np.outer(se, se)
    cal = full(sol.x)
    with open(args.out, "w") as fp:
        fp.write("# camera calibration of one robot (tools/camcalib/camcalib.py, issue 28), from %s\n" % args.features)
        fp.write("# least squares on the field lines; the nod offset is held at 0, the mounting takes it\n")
        fp.write("cmpack04-camcalib 1\n")
        for key, v in zip(KEYS, cal):
            fp.write("%s %.4f\n" % (key, v))
        fp.write("residual_px %.3f\nframes %d\nfeatures %d\n" % (rms, len(pr.frames), n))
    print("camcalib: %s: %d frames, %d features (%d gated out), residual rms %.3f px, median |r| %.3f px "
          "(nominal camera: rms %.2f px, each clipped at 10 px)" % (args.features, len(pr.frames), n, n_all - n,
                                                                    rms, med, rms0))
    for j, i in enumerate(FIT):
        print("  %-16s %8.4f  (se %.4f)" % (KEYS[i], cal[i], se[j]))
    worst = sorted(((abs(corr[a, b]), KEYS[FIT[a]], KEYS[FIT[b]]) for a in range(k) for b in range(a + 1, k)),
                   reverse=True)[:3]
    print("  largest correlations: " + ", ".join("%s/%s %.2f" % (a, b, c) for c, a, b in worst))


def read_calib(path):
    vals = {}
    with open(path) as fp:
        for line in fp:
            w = line.split()
            if len(w) == 2 and not w[0].startswith("#"):
                vals[w[0]] = float(w[1])
    return vals


def check_model(args):
    frames, pts = load_frames(args.reference)
    truth = read_calib(args.truth)
    cal = np.array([truth[k] for k in KEYS])
    worst, n = 0.0, 0
    for fr, q in zip(frames, pts):
        if len(q) == 0:
            continue
        r, t = camera(fr, cal)
        uv, _ = project(r, t, q[:, 0:3])
        worst = max(worst, float(np.max(np.hypot(uv[:, 0] - q[:, 3], uv[:, 1] - q[:, 4]))))
        n += len(q)
    print("camcalib model: %d points in %d frames, largest difference from the simulator's chain %.2e px" %
          (n, len(frames), worst))
    sys.exit(0 if n > 100 and worst < 1e-4 else 1)


def folded(truth):
    """The hidden calibration with its nod offset moved into the mounting (the docstring): the
    values a fit that holds the nod offset at 0 should find."""
    o = math.radians(truth["nod_offset_deg"])
    r = ry(o) @ rz(math.radians(truth["mount_yaw_deg"])) @ ry(math.radians(truth["mount_pitch_deg"])) @ \
        rx(math.radians(truth["mount_roll_deg"]))
    # r = Rz(yaw) Ry(pitch) Rx(roll): pitch = -asin(r20), yaw = atan2(r10, r00), roll = atan2(r21, r22).
    pitch = -math.asin(r[2, 0])
    yaw = math.atan2(r[1, 0], r[0, 0])
    roll = math.atan2(r[2, 1], r[2, 2])
    lens = np.array(LENS)
    m = ry(o) @ (lens + np.array([truth["mount_fwd_mm"], truth["mount_left_mm"], truth["mount_up_mm"]])) - lens
    out = dict(truth)
    out.update({"nod_offset_deg": 0.0, "mount_roll_deg": math.degrees(roll), "mount_pitch_deg": math.degrees(pitch),
                "mount_yaw_deg": math.degrees(yaw), "mount_fwd_mm": m[0], "mount_left_mm": m[1],
                "mount_up_mm": m[2]})
    return out


def table(args):
    short = ["tilt", "pan", "nod", "roll", "pitch", "yaw", "fwd", "left", "up"]
    print("# Camera calibration: hidden against estimated (tools/camcalib)\n")
    print("Per robot: the hidden errors (host_sim/camerr, drawn from the scenario's seed), the same with the nod "
          "offset moved into the mounting (what the fit can see), the estimate, and the residual (rms px). "
          "Angles in deg, displacements in mm.\n")
    print("| robot | row | " + " | ".join(short) + " | residual px |")
    print("|---|---|" + "---|" * len(short) + "---|")
    worst = np.zeros(9)
    for rb in args.robots:
        t = read_calib("%s/truth_%s.txt" % (args.dir, rb))
        e = read_calib("%s/robot_%s.txt" % (args.dir, rb))
        f = folded(t)
        print("| %s | hidden | " % rb + " | ".join("%.3f" % t[k] for k in KEYS) + " | |")
        print("| | folded | " + " | ".join("%.3f" % f[k] for k in KEYS) + " | |")
        print("| | estimate | " + " | ".join("%.3f" % e[k] for k in KEYS) + " | %.3f |" % e["residual_px"])
        worst = np.maximum(worst, [abs(e[k] - f[k]) for k in KEYS])
    print("\nLargest |estimate - folded| over the robots: " +
          ", ".join("%s %.3f" % (s, w) for s, w in zip(short, worst)))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    f = sub.add_parser("fit")
    f.add_argument("--features", required=True)
    f.add_argument("--out", required=True)
    c = sub.add_parser("check-model")
    c.add_argument("--reference", required=True)
    c.add_argument("--truth", required=True)
    t = sub.add_parser("table")
    t.add_argument("--dir", required=True)
    t.add_argument("--robots", nargs="+", required=True)
    args = ap.parse_args()
    {"fit": fit, "check-model": check_model, "table": table}[args.cmd](args)


if __name__ == "__main__":
    main()
