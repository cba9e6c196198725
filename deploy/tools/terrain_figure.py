#!/usr/bin/env python3
"""Side views of blind walks over terrain (docs/terrain.md): for each run folder of `pivot sim
--terrain FILE`, the ground's profile along the walk (the terrain file's features, sampled at
y = 0), the stance feet where they landed (steps.csv) and the COM's path (recording.csv), one
panel per run. Usage: terrain_figure.py OUT.png RUN_DIR:TERRAIN_FILE [RUN_DIR:TERRAIN_FILE ...]
(TERRAIN_FILE relative to deploy/config). Reads only the run folders and the terrain files."""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import yaml  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def profile(path):
    """The height along y = 0 of the slopes and steps (rough ground: not drawn; friction: shaded)."""
    with open(path if os.path.exists(path) else os.path.join(ROOT, "deploy", "config", path)) as f:
        doc = yaml.safe_load(f) or {}
    feats = doc.get("features") or []

    def height(x):
        z = 0.0
        for f in feats:
            if "slope" in f:
                s = f["slope"]
                lo, hi = s.get("from_x", 0.0), s.get("to_x", math.inf)
                if x > lo:
                    z += (min(x, hi) - lo) * math.tan(math.radians(s["angle_deg"]))
            if "step" in f and x >= f["step"]["x"]:
                z += f["step"]["height"]
        return z

    patches = [(f["friction"]["from_x"], f["friction"]["to_x"], f["friction"]["mu"]) for f in feats if "friction" in f]
    rough = [(f["rough"]["from_x"], f["rough"]["to_x"], f["rough"]["amplitude"]) for f in feats if "rough" in f]
    return height, patches, rough


def main():
    if len(sys.argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    out, runs = sys.argv[1], [a.split(":", 1) for a in sys.argv[2:]]
    fig, axes = plt.subplots(len(runs), 1, figsize=(11, 2.3 * len(runs)), squeeze=False)
    for ax, (run, terrain) in zip(axes[:, 0], runs):
        height, patches, rough = profile(terrain)
        with open(os.path.join(run, "steps.csv")) as f:
            steps = list(csv.DictReader(f))
        with open(os.path.join(run, "recording.csv")) as f:
            rec = list(csv.DictReader(f))
        with open(os.path.join(run, "summary.json")) as f:
            summary = yaml.safe_load(f)
        xs = [float(r["com_x"]) for r in rec[::10]]
        x_end = min(max(xs + [2.0]) + 0.5, 9.0)  # the first 9 m: a step of 5 cm stays visible
        grid = [-0.5 + i * (x_end + 0.5) / 2000 for i in range(2001)]
        ax.fill_between(grid, [height(x) for x in grid], min(height(x) for x in grid) - 0.5, color="0.85", step="post")
        ax.plot(grid, [height(x) for x in grid], color="0.3", lw=1)
        for lo, hi, mu in patches:
            if lo < x_end:
                ax.axvspan(lo, min(hi, x_end), color="tab:blue", alpha=0.06 + 0.1 * (1 - min(mu, 1)))
                ax.text(0.5 * (lo + min(hi, x_end)), height(lo) - 0.1, f"μ {mu}", ha="center", va="top", fontsize=7, color="tab:blue")
        for lo, hi, a in rough:
            ax.axvspan(lo, min(hi, x_end), color="tab:brown", alpha=0.06)
        ax.plot(xs, [float(r["com_z"]) for r in rec[::10]], color="tab:green", lw=1, label="COM")
        ax.plot([float(s["pivot_x"]) for s in steps], [float(s["pivot_z"]) - 0.02 for s in steps], "v", color="tab:red", ms=3,
                label="stance foot (contact point)")
        fell = summary.get("fall_reason") or ""
        ax.set_title(f"{terrain}: {summary.get('steps')} steps" + (f", fell: {fell}" if fell else ", no fall"), fontsize=9)
        ax.set_xlim(-0.5, x_end)
        ground = [height(x) for x in grid]
        ax.set_ylim(min(ground) - 0.15, max([float(r["com_z"]) for r in rec[::10]] + [0.8]) + 0.1)
        ax.set_ylabel("z [m]")
        ax.legend(loc="upper left", fontsize=7)
    axes[-1, 0].set_xlabel("x [m] (world, the walk's start at 0)")
    fig.suptitle(f"Blind walks over terrain (ODE, frictional), {summary.get('controller', '')}", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
