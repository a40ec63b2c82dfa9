#!/usr/bin/env python3
"""tournament.py - tables and pictures of the team-play tournaments (tools/tournament, issue 20).

    tournament.py --out DIR COMPARISON_DIR...   -> DIR/tournament.md, DIR/heatmap.png, DIR/sheet.png

Each COMPARISON_DIR holds one tournament's games, game_SEED_TAG.csv (one row each, written by
build/host/bin/tournament) with pos_SEED_TAG.csv and sheet_SEED_TAG.csv beside them. TAG xr:
team X played red, xb: X played blue; X is the configuration that plays red in the xr games.
The two games of a seed are a pair: with the colours swapped, the side, the kick-off and the
shirts cancel, so the pair's mean goal difference (X minus Y, per game) is the unit the
statistics count (a 95 % t-interval over the pairs, Wilcoxon's signed-rank test on them, the
sign test when every pair is a tie); per-game figures are given beside them.

Kicks (kicks_SEED_TAG.csv beside a game, when the tournament wrote them): per team and game,
where the kicks are made and where their balls would stop, in the kicking team's attack frame:
at a wall (within WALL_KICK_MM of one), in the attacking third, and of those the share whose
drawn line crosses the goal line inside the mouth, far enough to reach it ("on target"). From
the same files' goal and penalty rows (a tournament since issue 20e's tool): where each side's
goals come from (the last toucher's role, kick or contact, the scoring team's last kick: its
kicker's role, its third, at a wall or not, seconds before the goal) and its penalties by kind,
the penalised robot's role and the third it stood in. The game CSVs' penalties by kind are
rows of the team table (left out for older CSVs without them).

Team figures are means over the games of the fractions of camera frames (30 Hz) each game CSV
gives (tools/tournament/main.c says what each counts). The heat maps use the positions sampled
every 0.5 s in each team's attack frame (its own goal on the left), the games without radio
loss only; the field sheet is the first game's typical moment (one attacker, one supporter,
one defender in every team that plays roles).

Statistics and plots only through scipy and matplotlib (Debian's, /usr/bin/python3).
"""
import argparse
import collections
import csv
import glob
import math
import os
import re
import sys

import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Circle, Polygon, Rectangle  # noqa: E402
from scipy import stats  # noqa: E402

# The 2004 field (firmware/field/field_2004.c), mm.
LENGTH, WIDTH = 4200.0, 2700.0
BOX_DEPTH, BOX_HALF_W = 650.0, 650.0
GOAL_HALF_W, GOAL_DEPTH = 300.0, 300.0
CIRCLE_R = 300.0
FPS = 30.0                      # the game CSVs' sample rate (camera frames)
WALL_KICK_MM = 200.0            # a kick "at a wall": the ball's centre this close to one
THIRD_X = LENGTH / 6            # the attacking third begins here (attack frame)
BIN_MM = 100.0                  # heat map cells
MODES = ["search", "chase", "kick", "hold", "goto_wm", "avoid", "backoff", "position", "block"]
ROLE_LETTER = {"goalie": "G", "field": "F", "attacker": "A", "supporter": "S", "defender": "D"}
GAME_RE = re.compile(r"game_(\d+)_(xr|xb)\.csv$")


def fail(msg):
    print(f"tournament.py: {msg}", file=sys.stderr)
    sys.exit(2)


def read_rows(path):
    try:
        with open(path, newline="") as f:
            return list(csv.DictReader(f))
    except OSError as e:
        fail(f"cannot read {path}: {e.strerror}")


class Game:
    """One game seen from team X: goals and the team figures of X and Y."""

    def __init__(self, path, seed, tag):
        rows = read_rows(path)
        if len(rows) != 1:
            fail(f"{path}: expected one game row, found {len(rows)}")
        r = rows[0]
        self.seed, self.tag = seed, tag
        x, y = ("red", "blue") if tag == "xr" else ("blue", "red")
        self.colour = {"x": x, "y": y}
        try:
            self.config = {"x": r[f"{x}_config"], "y": r[f"{y}_config"]}
            self.radio_loss = float(r["radio_loss"])
            self.duration_s = float(r["duration_s"])
            self.team = {}
            for side, colour in (("x", x), ("y", y)):
                self.team[side] = {k[len(colour) + 1:]: float(v) for k, v in r.items() if k.startswith(colour + "_")
                                   and k != f"{colour}_config"}
        except (KeyError, ValueError) as e:
            fail(f"{path}: not a tournament game CSV ({e})")
        self.diff = self.team["x"]["goals"] - self.team["y"]["goals"]


def load_comparison(d):
    if not os.path.isdir(d):
        fail(f"{d}: no such directory (run make tournament)")
    games = []
    for path in sorted(glob.glob(os.path.join(d, "game_*.csv"))):
        m = GAME_RE.search(path)
        if m:
            games.append(Game(path, int(m.group(1)), m.group(2)))
    if not games:
        return None
    xs = {g.config["x"] for g in games}
    ys = {g.config["y"] for g in games}
    if len(xs) != 1 or len(ys) != 1:
        fail(f"{d}: the games mix configurations (X {sorted(xs)}, Y {sorted(ys)})")
    games.sort(key=lambda g: (g.seed, g.tag))
    return {"name": os.path.basename(os.path.normpath(d)), "dir": d, "games": games, "x": xs.pop(), "y": ys.pop()}


def t_interval(v):
    """Mean and 95 % t-interval of the values (the interval is None for fewer than two)."""
    v = np.asarray(v, dtype=float)
    m = float(np.mean(v))
    if len(v) < 2:
        return m, None
    h = stats.t.ppf(0.975, len(v) - 1) * float(np.std(v, ddof=1)) / math.sqrt(len(v))
    return m, (m - h, m + h)


def paired_test(d):
    """Wilcoxon signed-rank on the paired differences; the sign test when all are ties."""
    d = np.asarray(d, dtype=float)
    nz = d[d != 0]
    if len(nz) == 0:
        return "sign test", 1.0, "every pair a tie"
    try:
        # Ties dropped first (Wilcoxon's own way, zero_method "wilcox"), so the exact
        # distribution serves small samples instead of a normal approximation.
        res = stats.wilcoxon(nz)
        return "Wilcoxon signed-rank", float(res.pvalue), f"{len(nz)} of {len(d)} pairs not tied"
    except ValueError:
        k = int(np.sum(nz > 0))
        return "sign test", float(stats.binomtest(k, len(nz), 0.5).pvalue), f"{k} of {len(nz)} untied pairs for X"


def fmt_ci(m, ci, digits=2):
    if ci is None:
        return f"{m:+.{digits}f} (one value: no interval)"
    return f"{m:+.{digits}f} [{ci[0]:+.{digits}f}, {ci[1]:+.{digits}f}]"


def summarise(c):
    games = c["games"]
    by_seed = {}
    for g in games:
        by_seed.setdefault(g.seed, {})[g.tag] = g
    pairs = [(s, p["xr"].diff, p["xb"].diff) for s, p in sorted(by_seed.items()) if "xr" in p and "xb" in p]
    pair_mean = [(a + b) / 2.0 for _, a, b in pairs]
    diffs = [g.diff for g in games]
    out = {"n_games": len(games), "n_pairs": len(pairs), "pairs": pairs}
    out["game_mean"], out["game_ci"] = t_interval(diffs)
    if pairs:
        out["pair_mean"], out["pair_ci"] = t_interval(pair_mean)
        out["test"] = paired_test(pair_mean)
    out["wins"] = sum(d > 0 for d in diffs)
    out["draws"] = sum(d == 0 for d in diffs)
    out["losses"] = sum(d < 0 for d in diffs)
    return out


# (label, key in the game CSV, how to show the mean over games)
FIGURES = [
    ("goals per game", "goals", "{:.2f}"),
    ("own goals per game (last touch its own)", "own_goals", "{:.2f}"),
    ("kicks made per game", "kicks", "{:.1f}"),
    ("ball in its own half, % of time", "ball_own_half", "pct"),
    ("ball's mean x in its attack frame, mm", "ball_x_mm", "{:+.0f}"),
    ("ball at a wall (centre within 150 mm) in the half it attacks, % of time", "ball_wall_att", "pct"),
    ("two or more of it within 50 cm of the ball, % of time", "crowd", "pct"),
    ("mean distance between its field players, mm", "mate_dist_mm", "{:.0f}"),
    ("two or more field players attacking, % of time", "multi_attack", "pct"),
    ("no field player attacking, % of time", "no_attack", "pct"),
    ("role changes per minute (3 field players)", "role_changes", "permin"),
    ("changes of the set of attacking field players per minute", "handovers", "permin"),
    ("field-player seconds with the centre in its own box, per game", "box_frames", "sec"),
    ("... of them attacking", "box_attacking", "sec"),
    ("deepest into its own box, mm (max over games)", "box_depth_max_mm", "max"),
    ("penalties per game (the referee's)", "penalties", "{:.1f}"),
    ("robot-seconds penalised per game", "penalised_s", "{:.0f}"),
    ("... illegal defender penalties per game", "pen_defender", "{:.2f}"),
    ("... ball holding penalties per game", "pen_holding", "{:.2f}"),
    ("... pushing penalties per game", "pen_pushing", "{:.2f}"),
    ("... leaving the field penalties per game", "pen_leaving", "{:.2f}"),
]
PEN_KINDS = ["illegal_defender", "ball_holding", "pushing", "leaving_field"]
ROLES = ["goalie", "field", "attacker", "supporter", "defender"]


def figure(games, side, key, how):
    v = np.array([g.team[side][key] for g in games])
    if how == "pct":
        return f"{100 * v.mean():.1f}"
    if how == "permin":
        return f"{np.mean([g.team[side][key] / (g.duration_s / 60) for g in games]):.1f}"
    if how == "sec":
        return f"{v.mean() / FPS:.1f}"
    if how == "max":
        return f"{v.max():.0f}"
    return how.format(v.mean())


def at_wall(x, y):
    """The ball's centre within WALL_KICK_MM of a wall (attack frame or field frame alike)."""
    return LENGTH / 2 - abs(x) < WALL_KICK_MM or WIDTH / 2 - abs(y) < WALL_KICK_MM


def kick_figures(c):
    """Per side (x, y): the kick figures over the games that have a kicks file, or None."""
    out = {}
    for side in ("x", "y"):
        n_games = kicks = wall = stop_wall = third = on = 0
        for g in c["games"]:
            path = os.path.join(c["dir"], f"kicks_{g.seed}_{g.tag}.csv")
            if not os.path.exists(path):
                continue
            colour = g.colour[side]
            n_games += 1
            for r in read_rows(path):
                if r["event"] != "kick" or r["team"] != colour:
                    continue
                x, y, d = float(r["x_mm"]), float(r["y_mm"]), float(r["dist_mm"])
                a = math.radians(float(r["dir_deg"]))
                kicks += 1
                wall += at_wall(x, y)
                stop_wall += at_wall(float(r["stop_x_mm"]), float(r["stop_y_mm"]))
                if x > THIRD_X:
                    third += 1
                    to_line = (LENGTH / 2 - x) / math.cos(a) if math.cos(a) > 0 else math.inf
                    on += (to_line <= d and abs(y + (LENGTH / 2 - x) * math.tan(a)) < GOAL_HALF_W)
        if n_games == 0:
            return None
        out[side] = {"games": n_games, "per_game": kicks / n_games, "wall": wall / max(kicks, 1),
                     "stop_wall": stop_wall / max(kicks, 1), "third": third / max(kicks, 1),
                     "on": on / max(third, 1), "on_per_game": on / n_games}
    return out


def third_of(x):
    return "attacking third" if x > THIRD_X else ("own third" if x < -THIRD_X else "middle third")


def event_figures(c):
    """Per side (x, y), from the kicks files' goal and penalty rows (a newer tournament's): where
    the goals come from and who is penalised for what; None without such files."""
    C = collections.Counter
    out = {sd: {"games": 0, "goals": 0, "own_for": 0, "touch_role": C(), "touch": C(), "kick_role": C(), "zone": C(),
                "wall": 0, "kick_age": [], "pens": C(), "pen_zone": C()} for sd in ("x", "y")}
    for g in c["games"]:
        path = os.path.join(c["dir"], f"kicks_{g.seed}_{g.tag}.csv")
        if not os.path.exists(path):
            continue
        rows = read_rows(path)
        if rows and "role" not in rows[0]:
            return None  # an older kicks file
        for sd in ("x", "y"):
            o, colour = out[sd], g.colour[sd]
            o["games"] += 1
            for r in rows:
                if r["team"] != colour:
                    continue
                if r["event"] == "goal":
                    o["goals"] += 1
                    o["touch_role"][r["role"]] += 1
                    o["touch"][r["touch"]] += 1
                    if r["kick_t_s"]:
                        kx, ky = float(r["kick_x_mm"]), float(r["kick_y_mm"])
                        o["kick_role"][r["kick_role"]] += 1
                        o["zone"][third_of(kx)] += 1
                        o["wall"] += at_wall(kx, ky)
                        o["kick_age"].append(float(r["t_s"]) - float(r["kick_t_s"]))
                elif r["event"] == "own_goal":
                    o["own_for"] += 1  # scored for this side by the other's last touch
                elif r["event"] == "penalty":
                    o["pens"][(r["kick"], r["role"])] += 1
                    o["pen_zone"][(r["kick"], third_of(float(r["x_mm"])))] += 1
    if out["x"]["games"] == 0:
        return None
    return out


def md_events(c, ef):
    lines = ["Where the goals come from (kicks files: each goal's last toucher, and the scoring team's last kick "
             "before it, in its attack frame; own goals are the other side's last touch):", "",
             "| | X | Y |", "|---|---|---|"]
    cell = lambda f: f"| {f(ef['x'])} | {f(ef['y'])} |"
    lines.append("| goals by its own last touch, per game " + cell(lambda o: f"{o['goals'] / o['games']:.2f}"))
    lines.append("| goals it got from the other's last touch (own goals), per game " +
                 cell(lambda o: f"{o['own_for'] / o['games']:.2f}"))
    share = lambda d, k, n: f"{d.get(k, 0)} ({100 * d.get(k, 0) / max(n, 1):.0f} %)"
    for k in ("kick", "contact"):
        lines.append(f"| ... last touch a {k} " + cell(lambda o: share(o["touch"], k, o["goals"])))
    for role in ROLES:
        if any(ef[sd]["touch_role"].get(role) for sd in ("x", "y")):
            lines.append(f"| ... last touch by the {role} " + cell(lambda o: share(o["touch_role"], role, o["goals"])))
    for role in ROLES:
        if any(ef[sd]["kick_role"].get(role) for sd in ("x", "y")):
            lines.append(f"| ... the team's last kick by the {role} " +
                         cell(lambda o: share(o["kick_role"], role, o["goals"])))
    for z in ("attacking third", "middle third", "own third"):
        lines.append(f"| ... the team's last kick from the {z} " + cell(lambda o: share(o["zone"], z, o["goals"])))
    lines.append(f"| ... the team's last kick within {WALL_KICK_MM:.0f} mm of a wall " +
                 cell(lambda o: f"{o['wall']} ({100 * o['wall'] / max(o['goals'], 1):.0f} %)"))
    lines.append("| ... seconds from the team's last kick to the goal, median " +
                 cell(lambda o: f"{np.median(o['kick_age']):.1f}" if o["kick_age"] else "-"))
    lines.append("")
    lines.append("Penalties per game by kind and the penalised robot's role (and where it stood: own / middle / "
                 "attacking third):")
    lines.append("")
    lines.append("| kind, role | X | Y |")
    lines.append("|---|---|---|")
    for kind in PEN_KINDS:
        for role in ROLES:
            if any(ef[sd]["pens"].get((kind, role)) for sd in ("x", "y")):
                lines.append(f"| {kind}, {role} " + cell(lambda o: f"{o['pens'].get((kind, role), 0) / o['games']:.2f}"))
        zs = lambda o: " / ".join(f"{o['pen_zone'].get((kind, z), 0) / o['games']:.2f}"
                                  for z in ("own third", "middle third", "attacking third"))
        if any(ef[sd]["pen_zone"].get((kind, z)) for sd in ("x", "y") for z in ("own third", "middle third",
                                                                                   "attacking third")):
            lines.append(f"| {kind}, where (own / middle / attacking third) " + cell(zs))
    lines.append("")
    return lines


def md_comparison(c, s):
    games = c["games"]
    loss = games[0].radio_loss
    lines = [f"### {c['name']}: X = {c['x']} against Y = {c['y']}" + (f", radio loss {loss:g}" if loss else ""), ""]
    dur = games[0].duration_s
    lines.append(f"{s['n_games']} games of {dur:.0f} s ({s['n_pairs']} seeds, each played with X red and X blue).")
    lines.append("")
    lines.append("| | X | Y |")
    lines.append("|---|---|---|")
    lines.append(f"| configuration | {c['x']} | {c['y']} |")
    for label, key, how in FIGURES:
        if any(key not in g.team[sd] for g in games for sd in ("x", "y")):
            continue  # a game CSV of an older tournament: no such column
        lines.append(f"| {label} | {figure(games, 'x', key, how)} | {figure(games, 'y', key, how)} |")
    kf = kick_figures(c)
    if kf is not None:
        for label, key, fmt in (("kicks per game (kicks file)", "per_game", "{:.1f}"),
                                (f"kicks made at a wall (within {WALL_KICK_MM:.0f} mm), %", "wall", "pct"),
                                ("kicks whose ball would stop at a wall, %", "stop_wall", "pct"),
                                ("kicks made in the attacking third, %", "third", "pct"),
                                ("... of them on target (the line inside the mouth, reaching it), %", "on", "pct"),
                                ("on-target kicks from the attacking third per game", "on_per_game", "{:.1f}")):
            cell = [f"{100 * kf[sd][key]:.1f}" if fmt == "pct" else fmt.format(kf[sd][key]) for sd in ("x", "y")]
            lines.append(f"| {label} | {cell[0]} | {cell[1]} |")
    lines.append("")
    ef = event_figures(c)
    if ef is not None:
        lines += md_events(c, ef)
    lines.append("| goal difference X - Y | value |")
    lines.append("|---|---|")
    lines.append(f"| X wins / draws / losses (games) | {s['wins']} / {s['draws']} / {s['losses']} |")
    lines.append(f"| mean per game, 95 % t-interval over the {s['n_games']} games | "
                 f"{fmt_ci(s['game_mean'], s['game_ci'])} |")
    if s["n_pairs"]:
        lines.append(f"| mean per game, 95 % t-interval over the {s['n_pairs']} colour-swapped pairs | "
                     f"{fmt_ci(s['pair_mean'], s['pair_ci'])} |")
        name, p, note = s["test"]
        lines.append(f"| {name} on the pairs' differences | p = {p:.3g} ({note}) |")
        ci = s["pair_ci"]
        verdict = ("**above zero: X is better**" if ci is not None and ci[0] > 0 else
                   "**below zero: Y is better**" if ci is not None and ci[1] < 0 else
                   "**contains zero: no difference shown**")
        lines.append(f"| the pairs' 95 % interval | {verdict} |")
    lines.append("")
    lines.append("Games (score X : Y; X red in xr, blue in xb):")
    lines.append("")
    lines.append("| seed | X red | X blue |")
    lines.append("|---|---|---|")
    by_seed = {}
    for g in games:
        by_seed.setdefault(g.seed, {})[g.tag] = g
    for seed, p in sorted(by_seed.items()):
        cell = [f"{p[t].team['x']['goals']:.0f} : {p[t].team['y']['goals']:.0f}" if t in p else "-" for t in ("xr", "xb")]
        lines.append(f"| {seed} | {cell[0]} | {cell[1]} |")
    lines.append("")
    return lines


def load_positions(comparisons):
    """Rows of every pos_*.csv of the comparisons without radio loss: (config, role, x, y, bx, by)."""
    out = []
    for c in comparisons:
        if c["games"][0].radio_loss > 0:
            continue
        for path in sorted(glob.glob(os.path.join(c["dir"], "pos_*.csv"))):
            for r in read_rows(path):
                try:
                    out.append((r["config"], r["role"], float(r["attack_x_mm"]), float(r["attack_y_mm"]),
                                float(r["ball_attack_x_mm"]), float(r["ball_attack_y_mm"])))
                except (KeyError, ValueError) as e:
                    fail(f"{path}: not a tournament positions CSV ({e})")
    return out


def save_whole(fig, path):
    """The picture whole or not at all: written beside its place, then renamed over it."""
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=90)
    plt.close(fig)
    os.replace(tmp, path)


def draw_field(ax, goal_colours=None):
    """The field outline, lines, boxes and goals (field or attack frame, mm)."""
    l2, w2 = LENGTH / 2, WIDTH / 2
    ax.add_patch(Rectangle((-l2, -w2), LENGTH, WIDTH, fill=False, ec="white", lw=1.5))
    ax.plot([0, 0], [-w2, w2], color="white", lw=1)
    ax.add_patch(Circle((0, 0), CIRCLE_R, fill=False, ec="white", lw=1))
    for sgn in (-1, 1):
        x0 = sgn * l2
        ax.add_patch(Rectangle((min(x0, x0 - sgn * BOX_DEPTH), -BOX_HALF_W), BOX_DEPTH, 2 * BOX_HALF_W, fill=False,
                               ec="white", lw=1))
        col = goal_colours[sgn] if goal_colours else "white"
        ax.add_patch(Rectangle((min(x0, x0 + sgn * GOAL_DEPTH), -GOAL_HALF_W), GOAL_DEPTH, 2 * GOAL_HALF_W,
                               fc=col, ec="black", lw=0.5, alpha=0.9))
    ax.set_xlim(-l2 - GOAL_DEPTH - 50, l2 + GOAL_DEPTH + 50)
    ax.set_ylim(-w2 - 50, w2 + 50)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])


def heatmap(rows, path):
    panels = []
    for cfg, roles in (("roles-constraint", ("attacker", "supporter", "defender")),
                       ("roles-potential", ("attacker", "supporter", "defender")), ("all_chase", ("field",))):
        for role in roles:
            pts = [(x, y) for c, r, x, y, _, _ in rows if c == cfg and r == role]
            if pts:
                panels.append((f"{cfg}: {role}", pts))
    balls = {}
    for c, _, _, _, bx, by in rows:
        balls.setdefault(c, []).append((bx, by))
    for cfg in ("roles-constraint", "all_chase"):
        if cfg in balls:
            panels.append((f"ball, in {cfg}'s attack frame", balls[cfg]))
    if not panels:
        return False
    ncol = 4
    nrow = (len(panels) + ncol - 1) // ncol
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.2 * ncol, 3.2 * nrow), squeeze=False)
    xe = np.arange(-LENGTH / 2, LENGTH / 2 + BIN_MM, BIN_MM)
    ye = np.arange(-WIDTH / 2, WIDTH / 2 + BIN_MM, BIN_MM)
    for k, ax in enumerate(axes.flat):
        if k >= len(panels):
            ax.axis("off")
            continue
        title, pts = panels[k]
        a = np.array(pts)
        h, _, _ = np.histogram2d(a[:, 0], a[:, 1], bins=[xe, ye])
        h = h / h.sum() * 100.0
        ax.set_facecolor("#2e6b2e")
        # The scale stops at the 98th percentile of the occupied cells: a ball or a robot
        # stuck in a corner would otherwise leave the rest of the field black.
        vmax = float(np.percentile(h[h > 0], 98))
        im = ax.imshow(np.ma.masked_equal(h.T, 0), origin="lower", extent=[xe[0], xe[-1], ye[0], ye[-1]],
                       cmap="inferno", interpolation="nearest", vmin=0, vmax=vmax)
        draw_field(ax, {-1: "#777777", 1: "#dddddd"})
        ax.set_title(f"{title} ({len(pts)} samples)", fontsize=9)
        fig.colorbar(im, ax=ax, fraction=0.035, pad=0.02, extend="max", label="% of samples per 10 cm cell")
    fig.suptitle("Where each role stands (attack frame: own goal left, grey; opponent goal right, white), "
                 "every 0.5 s of the tournaments without radio loss", fontsize=11)
    fig.tight_layout()
    save_whole(fig, path)
    return True


def sheet(path_csv, path_png, title):
    rows = read_rows(path_csv)
    if not rows:
        return False
    fig, ax = plt.subplots(figsize=(11, 7.6))
    ax.set_facecolor("#2e6b2e")
    draw_field(ax, {-1: "#33bbee", 1: "#eedd22"})  # cyan goal at -x, yellow at +x
    colours = {"0": "#d62728", "1": "#1f4fd6"}
    r0 = rows[0]
    bx, by = float(r0["ball_x_mm"]), float(r0["ball_y_mm"])
    for r in rows:
        x, y, th = float(r["x_mm"]), float(r["y_mm"]), float(r["heading_rad"])
        col = colours.get(r["team"], "grey")
        c, s = math.cos(th), math.sin(th)
        corners = [(x + c * dx - s * dy, y + s * dx + c * dy) for dx, dy in ((110, 80), (-110, 80), (-110, -80),
                                                                             (110, -80))]
        ax.add_patch(Polygon(corners, closed=True, fc=col, ec="black", lw=0.8, zorder=3))
        ax.plot([x, x + 190 * c], [y, y + 190 * s], color="black", lw=2, zorder=4)
        ax.plot([x, float(r["belief_x_mm"])], [y, float(r["belief_y_mm"])], color="white", lw=0.6, ls=":", zorder=2)
        ax.plot(float(r["belief_x_mm"]), float(r["belief_y_mm"]), "o", mfc="none", mec="white", ms=5, zorder=2)
        mode = MODES[int(r["mode"])] if 0 <= int(r["mode"]) < len(MODES) else r["mode"]
        ax.text(x, y + 150, f"{ROLE_LETTER.get(r['role'], '?')}{r['number']} {mode}", ha="center", va="bottom",
                fontsize=8, color="white", weight="bold", zorder=5,
                bbox=dict(fc=col, ec="none", alpha=0.8, pad=1.5))
        if r["target_valid"] == "1":
            tx, ty = float(r["target_x_mm"]), float(r["target_y_mm"])
            ax.plot([x, tx], [y, ty], color=col, lw=1.2, ls="--", zorder=2)
            ax.plot(tx, ty, marker="X", color=col, mec="white", ms=11, zorder=4)
    ax.add_patch(Circle((bx, by), 42 * 1.6, fc="#ff8c00", ec="black", lw=0.8, zorder=6))
    ax.set_title(title, fontsize=10)
    legend = ("robot: team colour, black bar = heading; label: role (A attacker, S supporter, D defender, G goalie, "
              "F all-chase) number, mode;\nX = its positioning target (dashed: the way there); white ring = where it "
              "believes it is; orange = ball (drawn 1.6x)")
    fig.text(0.5, 0.015, legend, ha="center", fontsize=8)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    save_whole(fig, path_png)
    return True


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", required=True, help="where tournament.md, heatmap.png and sheet.png go")
    ap.add_argument("comparisons", nargs="+", help="one directory of game CSVs per comparison")
    a = ap.parse_args()
    if not os.path.isdir(a.out):
        fail(f"--out {a.out}: no such directory")
    comps = []
    for d in a.comparisons:
        c = load_comparison(d)
        if c is None:
            print(f"tournament.py: {d}: no games yet, left out", file=sys.stderr)
        else:
            comps.append(c)
    if not comps:
        fail("no games in any comparison (run make tournament)")
    md = ["# Team play in the simulator (issue 20)", "",
          "Made by `make tournament` (tools/tournament). Goal difference is X minus Y; each seed is played twice "
          "with the colours swapped, and the pair's mean is the unit of the interval and the test. Team figures "
          "are means over the games of camera-frame (30 Hz) fractions, against the simulator's truth.", ""]
    for c in comps:
        s = summarise(c)
        md += md_comparison(c, s)
        print(f"{c['name']}: {c['x']} vs {c['y']}: {s['n_games']} games, goal difference per game "
              f"{fmt_ci(s['pair_mean'], s['pair_ci']) if s['n_pairs'] else fmt_ci(s['game_mean'], s['game_ci'])}")
    rows = load_positions(comps)
    if heatmap(rows, os.path.join(a.out, "heatmap.png")):
        md += ["![where each role stands](heatmap.png)", ""]
    first = comps[0]
    g0 = min(first["games"], key=lambda g: (g.tag != "xr", g.seed))  # X red when there is such a game
    sheet_csv = os.path.join(first["dir"], f"sheet_{g0.seed}_{g0.tag}.csv")
    if os.path.exists(sheet_csv):
        srows = read_rows(sheet_csv)
        if srows:
            t = float(srows[0]["t_s"])
            title = (f"{first['name']}, seed {g0.seed}, X = {g0.config['x']} playing {'red' if g0.tag == 'xr' else 'blue'}"
                     f", t = {t:.1f} s, score red {srows[0]['red_goals']} : {srows[0]['blue_goals']} blue")
            if sheet(sheet_csv, os.path.join(a.out, "sheet.png"), title):
                md += ["![a typical moment](sheet.png)", ""]
    out_md = os.path.join(a.out, "tournament.md")
    tmp = out_md + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(md))
    os.replace(tmp, out_md)
    print(f"tournament.py: {out_md}")


if __name__ == "__main__":
    main()
