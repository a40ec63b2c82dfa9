#!/usr/bin/env python3
"""locgame.py - localisation in play from tools/locgame CSVs (one per seed): every robot's error
against the truth, per role (goalie: number 1, field players: 2-4), as percentiles; the share of
poses more than 1 m off; mirrored beliefs (nearer the point-mirrored true pose than the truth)
and how long each was held; a plot of the error over time per robot with the bad moments
marked; and for every episode more than 1 m off, what preceded it. Rows of a robot the
referee holds off the field (penalised, in games with the referee) are left out.

    locgame.py --out DIR seed_1.csv [seed_2.csv ...]   -> DIR/loc_game.md, DIR/loc_game.png
    locgame.py --check-aim ...                          exit 1 when the field players miss the aim
"""
import argparse
import os
import sys

import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FAR_MM = 1000.0          # "more than 1 m off"
MIRROR_HOLD_S = 2.0      # the aim: no mirrored pose held longer
LOOKBACK_S = 2.0         # an episode's causes are looked for this long before it starts
LANDMARK_GAP_FRAMES = 60 # 2 s of camera frames without a landmark
AIM = {"median_mm": 120.0, "p90_mm": 300.0, "far_share": 0.01}


def load(path):
    data = np.genfromtxt(path, delimiter=",", names=True)
    seed = os.path.basename(path).split("_")[-1].split(".")[0]
    if "penalised" in data.dtype.names:
        data = data[data["penalised"] == 0]  # held off the field by the referee: not playing
    return seed, data


def episodes(mask):
    """(start index, end index exclusive) of each run of True in mask."""
    out, start = [], None
    for i, m in enumerate(mask):
        if m and start is None:
            start = i
        if not m and start is not None:
            out.append((start, i))
            start = None
    if start is not None:
        out.append((start, len(mask)))
    return out


def causes(r, a, b):
    """What preceded the episode rows a..b of one robot's rows r (sorted by time)."""
    t0 = r["t_s"][a]
    before = (r["t_s"] >= t0 - LOOKBACK_S) & (r["t_s"] <= r["t_s"][min(b, len(r) - 1)])
    why = []
    gap = r["frames_since_landmark"][a]
    if gap >= LANDMARK_GAP_FRAMES:
        why.append(f"no landmark for {gap / 30.0:.1f} s")
    if np.any(r["situation"][before] > 0):
        kinds = set(int(v) for v in r["situation"][before] if v > 0)
        why.append("contact (" + "/".join({1: "robot", 2: "wall"}[k] for k in sorted(kinds)) + ")")
    if np.any(r["kicking"][before] > 0):
        why.append("kick")
    if np.any(np.diff(r["goals"][before]) > 0):
        why.append("goal: placed back at kick-off")
    if np.any(r["resets"][before] > 0):
        why.append("reset")
    if "bad_percepts" in r.dtype.names:
        bad = int(np.bitwise_or.reduce(r["bad_percepts"][before].astype(int)))
        if bad:
            why.append("bad percept (" + "/".join(n for bit, n in ((1, "beacon"), (2, "goal")) if bad & bit) + ")")
    if mirrored(r)[a]:
        why.append("mirrored")
    return ", ".join(why) if why else "unexplained"


def robot_rows(data, team, number):
    sel = (data["team"] == team) & (data["number"] == number)
    return data[sel]


def each_robot(runs):
    """(run index, seed, team, number, that robot's rows) for every robot present in every run."""
    for k, (seed, data) in enumerate(runs):
        for team in (0, 1):
            for number in (1, 2, 3, 4):
                r = robot_rows(data, team, number)
                if len(r) > 0:
                    yield k, seed, team, number, r


def mirrored(r):
    """Rows more than 1 m off and nearer the point-mirrored true pose than the truth."""
    return (r["err_mm"] > FAR_MM) & (r["mirror_err_mm"] < r["err_mm"] / 2)


def summarise(runs):
    roles = {"goalie": [], "field": []}
    far_eps, mirror_eps = [], []
    for _, seed, team, number, r in each_robot(runs):
        roles["goalie" if number == 1 else "field"].append(r["err_mm"])
        name = f"seed {seed} {'red' if team == 0 else 'blue'} {number}"
        for a, b in episodes(r["err_mm"] > FAR_MM):
            far_eps.append((name, r["t_s"][a], r["t_s"][b - 1] - r["t_s"][a] + 0.1,
                            float(np.max(r["err_mm"][a:b])), causes(r, a, b)))
        for a, b in episodes(mirrored(r)):
            mirror_eps.append((name, r["t_s"][a], r["t_s"][b - 1] - r["t_s"][a] + 0.1))
    stats = {}
    for role, errs in roles.items():
        if not errs:
            continue
        e = np.concatenate(errs)
        stats[role] = {"n": len(e), "median_mm": float(np.percentile(e, 50)),
                       "p90_mm": float(np.percentile(e, 90)), "max_mm": float(np.max(e)),
                       "far_share": float(np.mean(e > FAR_MM))}
    return stats, far_eps, mirror_eps


def per_robot_table(runs):
    lines = ["| seed | robot | median mm | p90 mm | max mm | > 1 m | heading median deg |",
             "|---|---|---|---|---|---|---|"]
    for _, seed, team, number, r in each_robot(runs):
        e = r["err_mm"]
        lines.append(f"| {seed} | {'red' if team == 0 else 'blue'} {number} | {np.median(e):.0f} | "
                     f"{np.percentile(e, 90):.0f} | {np.max(e):.0f} | {100 * np.mean(e > FAR_MM):.1f} % | "
                     f"{np.median(r['heading_err_deg']):.1f} |")
    return lines


def plot(runs, path):
    n = len(runs)
    fig, axes = plt.subplots(n, 2, figsize=(14, 2.6 * n), squeeze=False, sharex=True)
    for k, _, team, number, r in each_robot(runs):
        ax = axes[k][team]
        ax.plot(r["t_s"], r["err_mm"], lw=0.8, label=f"{number}" + (" (goalie)" if number == 1 else ""))
        far, mir = r["err_mm"] > FAR_MM, mirrored(r)
        ax.plot(r["t_s"][far & ~mir], r["err_mm"][far & ~mir], "x", ms=3, color="red")
        ax.plot(r["t_s"][mir], r["err_mm"][mir], "o", ms=3, mfc="none", color="purple")
    for k, (seed, data) in enumerate(runs):
        t, goals = data["t_s"], data["goals"]  # every row carries the game's goal count
        for team in (0, 1):
            ax = axes[k][team]
            for g in np.nonzero(np.diff(goals) > 0)[0]:
                ax.axvline(t[g + 1], color="green", ls="--", lw=0.8)
            ax.axhline(FAR_MM, color="grey", lw=0.5)
            ax.set_yscale("symlog", linthresh=100)
            ax.set_ylabel("error mm")
            ax.set_title(f"seed {seed}, {'red' if team == 0 else 'blue'}", fontsize=9)
            ax.legend(fontsize=7, loc="upper left", ncol=4)
    for ax in axes[-1]:
        ax.set_xlabel("game time s  (x: > 1 m off, o: mirrored, dashed: goal)")
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=None)
    ap.add_argument("--check-aim", action="store_true", help="exit 1 when field players miss the aim")
    ap.add_argument("csv", nargs="+")
    a = ap.parse_args()
    runs = [load(p) for p in sorted(a.csv, key=lambda p: int(os.path.basename(p).split("_")[-1].split(".")[0]))]
    stats, far_eps, mirror_eps = summarise(runs)
    md = ["# Localisation in play", "",
          f"{len(runs)} game(s) (seeds {', '.join(s for s, _ in runs)}), every robot every 100 ms.", "",
          "| role | poses | median mm | p90 mm | worst mm | > 1 m off |", "|---|---|---|---|---|---|"]
    for role, s in stats.items():
        md.append(f"| {role} | {s['n']} | {s['median_mm']:.0f} | {s['p90_mm']:.0f} | {s['max_mm']:.0f} | "
                  f"{100 * s['far_share']:.2f} % |")
    longest = max((d for _, _, d in mirror_eps), default=0.0)
    md += ["", f"Mirrored beliefs (> 1 m off and nearer the point-mirrored truth): {len(mirror_eps)}, "
           f"longest held {longest:.1f} s (aim: none over {MIRROR_HOLD_S:.0f} s).", "",
           f"Aim for field players: median <= {AIM['median_mm']:.0f} mm, p90 <= {AIM['p90_mm']:.0f} mm, "
           f"> 1 m off in under {100 * AIM['far_share']:.0f} % of poses.", "", "## Per robot", ""]
    md += per_robot_table(runs)
    md += ["", "## Episodes more than 1 m off, and what preceded them (2 s before to the end)", "",
           "| robot | from s | for s | worst mm | causes |", "|---|---|---|---|---|"]
    for name, t0, dur, worst, why in far_eps:
        md.append(f"| {name} | {t0:.1f} | {dur:.1f} | {worst:.0f} | {why} |")
    tally = {}
    for *_, why in far_eps:
        for c in why.split(", "):
            key = c.split(" for ")[0]
            tally[key] = tally.get(key, 0) + 1
    md += ["", "Causes over all episodes: " + ", ".join(f"{k} {v}" for k, v in sorted(tally.items(), key=lambda x: -x[1]))]
    text = "\n".join(md) + "\n"
    if a.out:
        os.makedirs(a.out, exist_ok=True)
        with open(os.path.join(a.out, "loc_game.md"), "w") as f:
            f.write(text)
        plot(runs, os.path.join(a.out, "loc_game.png"))
    print("\n".join(md[:4 + len(stats) + 3]))
    if a.check_aim:
        s = stats.get("field")
        ok = (s is not None and s["median_mm"] <= AIM["median_mm"] and s["p90_mm"] <= AIM["p90_mm"]
              and s["far_share"] < AIM["far_share"] and longest <= MIRROR_HOLD_S)
        print("loc-game aim:", "met" if ok else "MISSED")
        return 0 if ok else 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
