#!/usr/bin/python3
"""Top view of a simulator run, like the paper's Figs. 7-8.

Trajectories from trajectories.csv (robot,t,x,y,z,vx,vy,vz,speed) coloured by speed with a
colour bar; obstacles from the world JSON (format irbl-world v1): trunks/poles (cylinders) as
filled circles, branch and canopy spheres as light circles, walls (boxes) as rectangles; starts
(o) and goals (*) of every robot.

usage: plot_top.py --csv DIR/trajectories.csv [--world WORLD.json] --out DIR/top.png
                   [--title TEXT] [--dpi N]
Needs Python 3 and matplotlib (Debian: python3-matplotlib, hence /usr/bin/python3: a pyenv or venv
python3 earlier on PATH may lack it). Uses the Agg backend (no display).
"""
import argparse
import csv
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import LineCollection, PatchCollection  # noqa: E402
from matplotlib.patches import Circle, Rectangle  # noqa: E402


def read_trajectories(path):
    robots = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            r = int(row["robot"])
            robots.setdefault(r, []).append(
                (float(row["t"]), float(row["x"]), float(row["y"]), float(row["speed"])))
    for r in robots:
        robots[r].sort()
    return robots


def draw_obstacles(ax, world):
    trunks, crowns, walls = [], [], []
    for ob in world.get("obstacles", []):
        kind = ob.get("type")
        if kind == "cylinder":
            x, y = ob["center"]
            trunks.append(Circle((x, y), ob["radius"]))
        elif kind == "sphere":
            x, y, _ = ob["center"]
            crowns.append(Circle((x, y), ob["radius"]))
        elif kind == "box":
            lo, hi = ob["min"], ob["max"]
            walls.append(Rectangle((lo[0], lo[1]), hi[0] - lo[0], hi[1] - lo[1]))
    if crowns:
        ax.add_collection(PatchCollection(crowns, facecolor="#7fbf7f", edgecolor="none", alpha=0.25, zorder=1))
    if walls:
        ax.add_collection(PatchCollection(walls, facecolor="#555555", edgecolor="black", linewidth=0.3, zorder=2))
    if trunks:
        ax.add_collection(PatchCollection(trunks, facecolor="#6b4f2a", edgecolor="black", linewidth=0.3, zorder=2))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--csv", required=True)
    ap.add_argument("--world")
    ap.add_argument("--out", required=True)
    ap.add_argument("--title", default="")
    ap.add_argument("--dpi", type=int, default=150)
    args = ap.parse_args(argv)

    robots = read_trajectories(args.csv)
    world = {}
    if args.world:
        with open(args.world) as f:
            world = json.load(f)

    fig, ax = plt.subplots(figsize=(7.5, 6.5))
    draw_obstacles(ax, world)

    speeds = [p[3] for pts in robots.values() for p in pts]
    vmax = max(speeds) if speeds else 1.0
    norm = plt.Normalize(0.0, max(vmax, 1e-6))
    line = None
    for r, pts in sorted(robots.items()):
        if len(pts) < 2:
            continue
        segs = [[(a[1], a[2]), (b[1], b[2])] for a, b in zip(pts[:-1], pts[1:])]
        lc = LineCollection(segs, cmap="jet", norm=norm, linewidth=1.8, zorder=3)
        lc.set_array([0.5 * (a[3] + b[3]) for a, b in zip(pts[:-1], pts[1:])])
        line = ax.add_collection(lc)

    for k, task in enumerate(world.get("robots", [])):
        sx, sy, _ = task["start"]
        gx, gy, _ = task["goal"]
        ax.plot(sx, sy, "o", color="black", markersize=5, zorder=4, label="start" if k == 0 else None)
        ax.plot(gx, gy, "*", color="red", markersize=9, zorder=4, label="goal" if k == 0 else None)

    if line is not None:
        fig.colorbar(line, ax=ax, label="speed (m/s)", fraction=0.046, pad=0.03)
    ax.set_aspect("equal")
    ax.autoscale_view()
    # Frame the robots and the obstacle field (trunks and walls; canopy may hang over the edge).
    xs = [p[1] for pts in robots.values() for p in pts]
    ys = [p[2] for pts in robots.values() for p in pts]
    for t in world.get("robots", []):
        xs += [t["start"][0], t["goal"][0]]
        ys += [t["start"][1], t["goal"][1]]
    for ob in world.get("obstacles", []):
        if ob.get("type") == "cylinder":
            xs.append(ob["center"][0])
            ys.append(ob["center"][1])
        elif ob.get("type") == "box":
            xs += [ob["min"][0], ob["max"][0]]
            ys += [ob["min"][1], ob["max"][1]]
    if xs and ys:
        pad = 1.5
        ax.set_xlim(min(xs) - pad, max(xs) + pad)
        ax.set_ylim(min(ys) - pad, max(ys) + pad)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    title = args.title
    tau = (world.get("tau") or {}).get("value")
    if not title and world:
        title = "%s, seed %s" % (world.get("generator", ""), world.get("seed", ""))
        if tau is not None:
            title += ", tau = %.2f m (delta %.2f)" % (tau, world["tau"].get("delta", 0.0))
    ax.set_title(title)
    ax.grid(True, linewidth=0.3, alpha=0.5)
    if world.get("robots"):
        ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=args.dpi)
    return 0


if __name__ == "__main__":
    sys.exit(main())
