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
The field model is firmware/field/field_2004.c's lines, 25 mm wide: seven straight lines and the
centre circle (72-gons: their chords are within 0.3 mm of the circles). Each feature's residual is
its image distance (px) from the model's chord midpoint on the nearest line (chord_residual), so
the cost is in pixels, where the features' errors are alike at every range.

Observability (cam.h's chain): a nod offset is exactly a mounting pitch plus a displacement. The
reading less the offset, Ry(-(nod - o)) = Ry(-nod) Ry(o), and Ry(o) T(L) = T(Ry(o) L) Ry(o) with
L the nod joint's lever to the camera: the same camera for every head angle. So the fit holds
the nod offset at 0 and the mounting takes it (pitch + o, displacement Ry(o)(L + m) - L): the
file's camera is the robot's camera, its nod offset is not the robot's. The tilt offset turns the
camera about the neck's axis, which the pan turns against the camera's axes (at pan 0 it is the
mounting's pitch again, about another point): the poses pan to +-45 deg. The pan offset turns it
about the pan axis, which the nod tilts against the camera's up axis (at nod 0 it is the
mounting's yaw): the poses nod from -15 to 45 deg. The fit reports the correlations left.
"""
import argparse
import math
import os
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
L2, W2, BOX_X, BOX_Y, CIRCLE_R, LINE_W = 2100.0, 1350.0, 2100.0 - 650.0, 650.0, 300.0, 25.0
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
    """The field's lines as rows (centre line x0 y0 x1 y1, then its two edges the same way, the
    edges offset by half the line's width to the same sides)."""
    hw = LINE_W / 2.0
    seg = []
    for (ax, ay), (bx, by) in LINES:
        n = np.array([-(by - ay), bx - ax]) / math.hypot(bx - ax, by - ay)
        seg.append((ax, ay, bx, by, ax + hw * n[0], ay + hw * n[1], bx + hw * n[0], by + hw * n[1],
                    ax - hw * n[0], ay - hw * n[1], bx - hw * n[0], by - hw * n[1]))
    t = np.linspace(0, 2 * math.pi, CIRCLE_N + 1)
    for k in range(CIRCLE_N):
        row = []
        for r in (CIRCLE_R, CIRCLE_R + hw, CIRCLE_R - hw):
            row += [r * math.cos(t[k]), r * math.sin(t[k]), r * math.cos(t[k + 1]), r * math.sin(t[k + 1])]
        seg.append(tuple(row))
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


def image_segment(r, t, seg):
    """Ground segments (x0 y0 x1 y1 rows) in the image, clipped to NEAR_MM in front; NaN where
    behind."""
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


def image_lines(r, t, seg):
    """The centre lines and both edges of every line in the image."""
    return tuple(image_segment(r, t, seg[:, 4 * q:4 * q + 4]) for q in range(3))


def seg_dist(p, pa, pb):
    """Each point's distance to each segment (pa -> pb), N x M; inf for a segment behind."""
    ab = pb - pa
    ap = p[:, None, :] - pa[None, :, :]
    l2 = np.maximum((ab ** 2).sum(axis=1), 1e-12)
    u = np.clip((ap * ab[None]).sum(axis=2) / l2[None], 0.0, 1.0)
    fx = pa[None, :, 0] + u * ab[None, :, 0]
    fy = pa[None, :, 1] + u * ab[None, :, 1]
    d = np.hypot(p[:, None, 0] - fx, p[:, None, 1] - fy)
    return np.where(np.isnan(d), np.inf, d)


def unit(a, b):
    d = b - a
    return d / np.maximum(np.hypot(d[:, 0], d[:, 1]), 1e-12)[:, None]


def chord_residual(p, along_col, img):
    """A feature's residual: the chord's midpoint against the model's. A chord along a row (a
    column) across a line ends on the line's two projected edges, so the model's midpoint is
    halfway between the edges' crossings of the feature's row (column); perspective makes that
    differ from the projected centre line (by about f h w^2 / D^3 for a line of half-width w at
    D from a camera h high: a few tenths of a pixel at 0.3 m). The offset along the row is
    scaled by the sine of the line's angle to it: a distance across the line, the same weight for
    a feature whichever the line's direction. Beyond a segment's ends the distance past the end
    is added (hypot), and the residual is the least over the segments: a continuous function of
    the calibration, as the finite differences of the Jacobian need (a residual that jumped where
    the nearest line changes would swamp them)."""
    (ca, cb), (ea, eb), (fa, fb) = img
    px, py = p[:, 0:1], p[:, 1:2]
    col = along_col[:, None]
    dc = unit(ca, cb)
    length = np.hypot(cb[:, 0] - ca[:, 0], cb[:, 1] - ca[:, 1])
    u = (px - ca[None, :, 0]) * dc[None, :, 0] + (py - ca[None, :, 1]) * dc[None, :, 1]
    past = np.maximum(0.0, np.maximum(-u, u - length[None, :]))
    # A row chord moves along x: a line's crossing of the row is offset from the feature by its
    # signed distance over its direction's y share (x share for a column chord).
    off = 0.0
    for a, b in ((ea, eb), (fa, fb)):
        d = unit(a, b)
        sd = d[None, :, 0] * (py - a[None, :, 1]) - d[None, :, 1] * (px - a[None, :, 0])
        share = np.where(col, d[None, :, 0], d[None, :, 1])
        share = np.where(np.abs(share) > 1e-6, share, 1e-6)
        off = off + 0.5 * sd / share
    across = off * np.abs(np.where(col, dc[None, :, 0], dc[None, :, 1]))
    r = np.hypot(across, past)
    r = np.where(np.isfinite(r), r, 1e3)
    return np.min(r, axis=1)


def load_frames(path):
    """Frames (F lines) and each frame's rows: R/C features as (col, row, 0 row chord / 1 column
    chord), Q reference points as (x, y, z, col, row)."""
    frames, pts = [], []
    with open(path) as fp:
        for line in fp:
            w = line.split()
            if not w or w[0].startswith("#"):
                continue
            if w[0] == "F":
                frames.append(tuple(float(v) for v in w[2:10]))
                pts.append([])
            elif w[0] in ("R", "C"):
                pts[-1].append((float(w[1]), float(w[2]), 0.0 if w[0] == "R" else 1.0))
            elif w[0] == "Q":
                pts[-1].append(tuple(float(v) for v in w[1:6]))
    return frames, [np.array(p, dtype=float).reshape(-1, 3 if not p or len(p[0]) == 3 else 5) for p in pts]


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
            g = ground(r, t, p[:, :2])
            keep = (np.abs(g[:, 0]) < L2 - FIELD_MARGIN) & (np.abs(g[:, 1]) < W2 - FIELD_MARGIN) & \
                   (np.hypot(g[:, 0] - t[0], g[:, 1] - t[1]) < RANGE_MM)
            if keep.sum() < 10:
                continue
            # The lines near the view (nominal camera, 40 px around the image): the rest never
            # come nearest.
            pa, pb = image_segment(r, t, seg[:, 0:4])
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

    def frame_residuals(self, cal, i):
        r, t = camera(self.frames[i], cal)
        p = self.pts[i]
        return chord_residual(p[:, :2], p[:, 2] > 0.5, image_lines(r, t, self.segs[i]))

    def residuals(self, x):
        cal = full(x)
        return np.concatenate([self.frame_residuals(cal, i)[m] for i, m in enumerate(self.mask)])

    def gate(self, x, px):
        cal = full(x)
        for i in range(len(self.frames)):
            self.mask[i] = self.frame_residuals(cal, i) < px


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
    rms0 = math.sqrt(float(np.mean(np.minimum(r0, 10.0) ** 2)))
    # Standard errors from the Jacobian at the solution (s^2 (J^T J)^-1). The features of a frame
    # are not independent (row and column chords share pixels, a frame's segmentation errors
    # are alike), so these are lower bounds; the simulator's checks measure the real error.
    jtj = sol.jac.T @ sol.jac
    cov = np.linalg.inv(jtj) * (res @ res) / max(1, n - k)
    se = np.sqrt(np.diag(cov))
    corr = cov / np.outer(se, se)
    cal = full(sol.x)
    # Whole or not at all (as common/afile.h for the C tools): a temporary file beside it, renamed.
    tmp = args.out + ".tmp"
    with open(tmp, "w") as fp:
        fp.write("# camera calibration of one robot (tools/camcalib/camcalib.py, issue 28), from %s\n" % args.features)
        fp.write("# least squares on the field lines; the nod offset is held at 0, the mounting takes it\n")
        fp.write("cmpack04-camcalib 1\n")
        for key, v in zip(KEYS, cal):
            fp.write("%s %.4f\n" % (key, v))
        fp.write("residual_px %.3f\nframes %d\nfeatures %d\n" % (rms, len(pr.frames), n))
        fp.flush()
        os.fsync(fp.fileno())
    os.replace(tmp, args.out)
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
