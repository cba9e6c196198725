#!/usr/bin/python3
"""The figures of docs/results.md's "Figures" section, made again from fresh runs: pivot sim of the
default controller (controller.yaml) and of the paper's (paper.yaml) on the ODE plant as
plant.yaml has it, each from the nominal start (STEPS steps) and from five perturbed starts
(seeds 1-5, 60 steps), then pivot plot of each with its perturbed starts overlaid, and the PNGs
(and the default's walk.gif) copied into docs/figures. Usage: deploy/pivot figures [--out DIR]
[--steps N] [--no-copy]"""
import argparse
import os
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BIN = os.path.join(os.environ.get("PIVOT_BUILD_DIR", os.path.join(ROOT, "build")), "bin")
FIGURES = ["phase_space", "postimpact", "orbits", "torques", "com_height"]


def sim(out, controller, steps, seed=None):
    cmd = [os.path.join(BIN, "pivot_sim"), "--controller", controller, "--steps", str(steps), "--out", out, "--quiet"]
    if seed is not None:
        cmd += ["--seed", str(seed)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode not in (0, 4):  # 4: the walk fell, a result like any other
        sys.exit(f"pivot figures: {' '.join(cmd)} failed ({r.returncode}):\n{r.stderr}")
    fell = r.returncode == 4
    print(f"  {controller}{'' if seed is None else f' seed {seed}'}: {'FELL' if fell else 'walked'} ({out})", flush=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=os.path.join(ROOT, "run", "figures"))
    ap.add_argument("--steps", type=int, default=100)
    ap.add_argument("--no-copy", action="store_true", help="leave docs/figures as it is")
    a = ap.parse_args()
    for controller, suffix in (("controller.yaml", ""), ("paper.yaml", "_paper")):
        base = os.path.join(a.out, "default" if not suffix else "paper")
        print(f"pivot figures: {controller}", flush=True)
        sim(base, controller, a.steps)
        seeds = []
        for seed in range(1, 6):
            d = f"{base}_seed{seed}"
            sim(d, controller, 60, seed)
            seeds.append(d)
        plot = [sys.executable, os.path.join(ROOT, "deploy", "tools", "pivot_plot.py"), base, *seeds]
        if suffix:
            plot.append("--no-movie")
        subprocess.run(plot, check=True)
        if a.no_copy:
            continue
        for name in FIGURES:
            shutil.copy(os.path.join(base, name + ".png"), os.path.join(ROOT, "docs", "figures", name + suffix + ".png"))
        if not suffix:
            shutil.copy(os.path.join(base, "walk.gif"), os.path.join(ROOT, "docs", "figures", "walk.gif"))
    print("pivot figures: " + ("left in " + a.out if a.no_copy else "docs/figures updated from " + a.out))


if __name__ == "__main__":
    main()
