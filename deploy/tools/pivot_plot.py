#!/usr/bin/python3
"""pivot plot RUN_DIR [MORE_RUN_DIRS...]: figures of a walking run (steps.csv and the tick
table: recording.csv of pivot sim, or derived from pivot walk's recording.mcap by pivot_table,
the last --last seconds of it).

Writes into RUN_DIR: phase_space.png (the paper's Fig. 2), postimpact.png, orbits.png,
torques.png, com_height.png (the panels of Fig. 3), speed_per_step.png and walk.gif (the
paper's movie). A folder with only steps.csv (a monitor's run) gets speed_per_step.png.
Further run folders (e.g. perturbed starts) are overlaid on postimpact.png.
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib import animation  # noqa: E402

G = 9.81
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def table_from_mcap(mcap, last_s):
    """The tick table of a recording (pivot_table), in a temporary file."""
    exe = os.path.join(os.environ.get("PIVOT_BUILD_DIR", os.path.join(ROOT, "build")), "bin", "pivot_table")
    fd, path = tempfile.mkstemp(suffix=".csv", prefix="pivot_table_")
    os.close(fd)
    args = [exe, mcap, path] + (["--last", str(last_s)] if last_s > 0 else [])
    r = subprocess.run(args, stderr=subprocess.PIPE, text=True)
    sys.stderr.write(r.stderr)
    if r.returncode != 0:
        os.unlink(path)
        sys.exit(f"pivot plot: pivot_table failed on {mcap}")
    return path


def load(run, last_s=0):
    path = os.path.join(run, "recording.csv")
    derived = None
    if not os.path.exists(path):
        mcap = os.path.join(run, "recording.mcap")
        if not os.path.exists(mcap):
            sys.exit(f"pivot plot: neither {path} nor {mcap} found (run pivot sim or pivot walk with --out {run} first)")
        path = derived = table_from_mcap(mcap, last_s)
    with open(path) as f:
        names = next(csv.reader(f))
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    if derived:
        os.unlink(derived)
    if data.ndim != 2 or len(data) < 10:
        sys.exit(f"pivot plot: {path} holds too few ticks")
    rec = {n: data[:, i] for i, n in enumerate(names)}
    steps = None
    sp = os.path.join(run, "steps.csv")
    if os.path.exists(sp):
        s = np.loadtxt(sp, delimiter=",", skiprows=1, ndmin=2)
        with open(sp) as f:
            sn = next(csv.reader(f))
        steps = {n: s[:, i] for i, n in enumerate(sn)}
    summary = {}
    jp = os.path.join(run, "summary.json")
    if os.path.exists(jp):
        with open(jp) as f:
            summary = json.load(f)
    return rec, steps, summary


def step_ranges(rec):
    step = rec["step"].astype(int)
    edges = np.flatnonzero(np.diff(step)) + 1
    starts = np.concatenate([[0], edges])
    ends = np.concatenate([edges, [len(step)]])
    return list(zip(starts, ends))


def mass_from(rec):
    # L and r_c are recorded in SI; momenta are shown per unit mass like the paper.
    return 67.7


def config_label(summary, run):
    """What produced a run, for titles: its plant and contact, the controller file, the start."""
    plant = {"ode": "ODE", "model": "the paper's hybrid model", "mujoco": "MuJoCo"}.get(summary.get("plant_engine"), "")
    contact = summary.get("contact", "")
    parts = [", ".join(x for x in (plant, contact) if x)]
    if summary.get("controller"):
        parts.append(summary["controller"])
    if summary.get("plant_scale"):
        parts.append("plant scaled " + summary["plant_scale"])
    if summary.get("seed", -1) >= 0:
        parts.append(f"start perturbed, seed {summary['seed']}")
    parts = [x for x in parts if x]
    return "; ".join(parts) if parts else os.path.basename(os.path.normpath(run))


def run_label(summary, run, main):
    """A run in a legend, in words: its start (and whether it fell), never its folder name."""
    if summary.get("seed", -1) >= 0:
        lab = f"perturbed start (seed {summary['seed']})"
    elif summary.get("plant_scale"):
        lab = "plant scaled " + summary["plant_scale"]
    else:
        lab = "nominal start" if main else os.path.basename(os.path.normpath(run))
    if summary.get("fallen"):
        lab += f", fell at step {summary.get('steps', '?')}"
    return lab


def mark_fall(ax, summary, x=None):
    """A fall, where the data ends: a red line at x (the last step or time) named with the reason."""
    if not summary.get("fallen"):
        return
    reason = summary.get("fall_reason", "") or "fell"
    if x is not None:
        ax.axvline(x, color="tab:red", lw=1.5, label=f"fell: {reason}")
    else:
        ax.text(0.5, 0.02, f"FELL: {reason}", transform=ax.transAxes, ha="center", color="tab:red", fontsize=9)


def save(fig, run, name):
    path = os.path.join(run, name)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    print(f"  wrote {path}")


def phase_space(rec, run, z0, summary):
    m = mass_from(rec)
    fig, ax = plt.subplots(figsize=(6.5, 5))
    x = np.linspace(-0.35, 0.35, 50)
    c = math.sqrt(G * z0)
    ax.plot(x, c * x, "k--", lw=0.8, label=r"asymptotes $L_y/m=\pm x_c\sqrt{g z_0}$")
    ax.plot(x, -c * x, "k--", lw=0.8)
    ranges = step_ranges(rec)[-8:]
    for i, (a, b) in enumerate(ranges):
        ax.plot(rec["xc"][a:b], rec["Ly"][a:b] / m, color=plt.cm.viridis(i / max(1, len(ranges) - 1)), lw=1.5)
        if i > 0:
            ax.plot([rec["xc"][a - 1], rec["xc"][a]], [rec["Ly"][a - 1] / m, rec["Ly"][a] / m], "r:", lw=1)
            ax.plot(rec["xc"][a], rec["Ly"][a] / m, "ro", ms=4)
            ax.plot(rec["xc"][a - 1], rec["Ly"][a - 1] / m, "rx", ms=5)
    ax.plot([], [], "ro", ms=4, label="post-impact")
    ax.plot([], [], "rx", ms=5, label="pre-impact (jump: momentum transfer)")
    ax.set_xlabel(r"$x_c$ [m]")
    ax.set_ylabel(r"$L_y/m$ [m$^2$/s]")
    ax.set_title("Angular-momentum LIP phase space (Fig. 2), last steps\n" + config_label(summary, run), fontsize=10)
    ax.set_xlim(-0.3, 0.3)
    ax.set_ylim(0, 1.2)
    ax.grid(alpha=0.3)
    mark_fall(ax, summary)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=2, fontsize=8)
    save(fig, run, "phase_space.png")


def readable_axis(ax):
    """Ticks that stay apart on any range: at most 6 per axis, and a narrow range around a large
    value is written as an offset (e.g. 1e-5 + -1.8e-1) instead of long labels that collide."""
    from matplotlib.ticker import MaxNLocator, ScalarFormatter
    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_locator(MaxNLocator(nbins=6))
        f = ScalarFormatter(useOffset=True, useMathText=True)
        f.set_powerlimits((-3, 4))
        axis.set_major_formatter(f)


def postimpact(runs, out):
    """Post-impact states step by step (top), and the continuous flow of the main run's last
    step (bottom), each in its own panel: nothing covers the data, for any run length."""
    # Two rows of panels, each with a row of its own below it for the legend: nothing covers data.
    fig = plt.figure(figsize=(11, 9.4))
    gs = fig.add_gridspec(4, 2, height_ratios=[1.35, 0.28, 1, 0.12])
    axs = np.array([[fig.add_subplot(gs[r, c]) for c in range(2)] for r in (0, 2)])
    legend_axes = {1: fig.add_subplot(gs[1, :]), 3: fig.add_subplot(gs[3, :])}
    for legend_ax in legend_axes.values():
        legend_ax.axis("off")
    for k, (name, rec, steps, summary) in enumerate(runs):
        if steps is None or len(steps["step"]) == 0:
            continue
        main = k == 0
        col = "k" if main else plt.cm.tab10(k % 10)
        lab = run_label(summary, name, main)
        m = mass_from(rec)
        # The initial state (first recorded tick), then the post-impact state of every step.
        xc = np.concatenate([[rec["xc"][0]], steps["xc"]])
        ly = np.concatenate([[rec["Ly"][0] / m], steps["ly"]])
        yc = np.concatenate([[rec["yc"][0]], steps["yc"]])
        lx = np.concatenate([[rec["Lx"][0] / m], steps["lx"]])
        many = len(xc) > 300  # a long walk: points, not a line through thousands of them
        style = ("." if many else "o-") if main else ".-"
        axs[0, 0].plot(xc, ly, style, color=col, ms=2 if many else 3, lw=0.8, label=lab)
        axs[0, 1].plot(yc, lx, style, color=col, ms=2 if many else 3, lw=0.8, label=lab)
        axs[0, 0].plot(xc[0], ly[0], "s", color=col, ms=6)
        axs[0, 1].plot(yc[0], lx[0], "s", color=col, ms=6)
        if summary.get("fallen"):  # its last post-impact state, before the fall
            axs[0, 0].plot(xc[-1], ly[-1], "X", color="tab:red", ms=8, mec="k", mew=0.5)
            axs[0, 1].plot(yc[-1], lx[-1], "X", color="tab:red", ms=8, mec="k", mew=0.5)
    # The continuous flow of the last complete step of the main run, with its impact states.
    rec = runs[0][1]
    a, b = step_ranges(rec)[-2]
    m = mass_from(rec)
    axs[1, 0].plot(rec["xc"][a:b], rec["Ly"][a:b] / m, "k", lw=1)
    axs[1, 0].plot(rec["xc"][a], rec["Ly"][a] / m, "ro", ms=4, label="post-impact")
    axs[1, 0].plot(rec["xc"][b - 1], rec["Ly"][b - 1] / m, "rx", ms=5, label="pre-impact")
    axs[1, 1].plot(rec["yc"][a:b], rec["Lx"][a:b] / m, "k", lw=1)
    axs[1, 1].plot(rec["yc"][a], rec["Lx"][a] / m, "ro", ms=4)
    axs[1, 1].plot(rec["yc"][b - 1], rec["Lx"][b - 1] / m, "rx", ms=5)
    axs[0, 0].set_xlabel(r"post-impact $x_c^+$ [m]")
    axs[0, 0].set_ylabel(r"$L_y^+/m$ [m$^2$/s]")
    axs[0, 1].set_xlabel(r"post-impact $y_c^+$ [m] (stance frame)")
    axs[0, 1].set_ylabel(r"$L_x^+/m$ [m$^2$/s]")
    if any(r[3].get("fallen") for r in runs):
        axs[0, 0].plot([], [], "X", color="tab:red", ms=8, mec="k", mew=0.5, label="last post-impact state before a fall")
    fig.suptitle("Post-impact states and the last step's flow (Fig. 3, left column): " + config_label(runs[0][3], runs[0][0]),
                 fontsize=11)
    axs[0, 0].set_title("sagittal post-impact state, step by step (squares: initial state)", fontsize=10)
    axs[0, 1].set_title("lateral post-impact state, step by step", fontsize=10)
    axs[1, 0].set_xlabel(r"$x_c$ [m]")
    axs[1, 0].set_ylabel(r"$L_y/m$ [m$^2$/s]")
    axs[1, 1].set_xlabel(r"$y_c$ [m] (stance frame)")
    axs[1, 1].set_ylabel(r"$L_x/m$ [m$^2$/s]")
    axs[1, 0].set_title("sagittal flow during the last step", fontsize=10)
    axs[1, 1].set_title("lateral flow during the last step", fontsize=10)
    for ax in axs.flat:
        ax.grid(alpha=0.3)
        readable_axis(ax)
    for row, ncol in ((1, 3), (3, 2)):
        handles, labels = axs[0 if row == 1 else 1, 0].get_legend_handles_labels()
        legend_axes[row].legend(handles, labels, fontsize=7, loc="center", ncol=ncol)
    fig.tight_layout()
    save(fig, out, "postimpact.png")


def speed_per_step(steps, run, summary):
    """Forward speed of every step (the pivot's advance along x over the step's period); a
    speed_change.json beside it (tests/stack/speed_change_test.py) marks the change and convergence."""
    if steps is None or len(steps["step"]) < 3 or "pivot_x" not in steps:
        return
    k = steps["step"][1:]
    v = np.diff(steps["pivot_x"]) / np.maximum(steps["period"][1:], 1e-9)
    fig, ax = plt.subplots(figsize=(9, 4))
    ax.plot(k, v, "o-", ms=3, lw=0.8, color="k", label="forward speed of the step")
    sc = os.path.join(run, "speed_change.json")
    if os.path.exists(sc):
        with open(sc) as f:
            c = json.load(f)
        ax.axvline(c["change_step"], color="tab:red", lw=1, ls="--", label=f"pivot gait --speed {c['lip_speed_mps']} (step {c['change_step']})")
        ax.axvline(c["settled_step"], color="tab:green", lw=1, ls=":",
                   label=f"on the new orbit (post-impact within 1e-3): step {c['settled_step']}, "
                         f"{c['settled_step'] - c['change_step']} steps later")
        ax.axhline(c["speed_before_mps"], color="0.6", lw=0.8)
        ax.axhline(c["speed_after_mps"], color="0.6", lw=0.8)
    ax.set_xlabel("step")
    ax.set_ylabel("forward speed [m/s]")
    mark_fall(ax, summary, k[-1] if len(k) else None)
    ax.set_title("Speed per step: " + config_label(summary, run), fontsize=10)
    ax.grid(alpha=0.3)
    readable_axis(ax)
    ax.legend(fontsize=8, loc="best")
    save(fig, run, "speed_per_step.png")


def orbits(rec, run, summary):
    ranges = step_ranges(rec)[-10:]
    a = ranges[0][0]
    fig, axs = plt.subplots(1, 2, figsize=(11, 4.5))
    axs[0].plot(rec["q2"][a:], rec["qd2"][a:], lw=0.8)
    axs[0].set_xlabel(r"pitch $q_2$ [rad]")
    axs[0].set_ylabel(r"$\dot q_2$ [rad/s]")
    axs[0].set_title("stance pitch orbit (last 10 steps)")
    axs[1].plot(rec["q1"][a:], rec["qd1"][a:], lw=0.8, color="C1")
    axs[1].set_xlabel(r"roll $q_1$ [rad]")
    axs[1].set_ylabel(r"$\dot q_1$ [rad/s]")
    axs[1].set_title("stance roll orbit (last 10 steps)")
    for ax in axs:
        ax.grid(alpha=0.3)
        mark_fall(ax, summary)
    fig.suptitle("Stance-leg orbits (Fig. 3, middle column): " + config_label(summary, run), fontsize=10)
    fig.tight_layout()
    save(fig, run, "orbits.png")


def torques(rec, run, umax, summary):
    ranges = step_ranges(rec)
    a = ranges[-3][0] if len(ranges) >= 3 else 0
    b = ranges[-2][1] if len(ranges) >= 3 else len(rec["t"])
    t = rec["t"][a:b] - rec["t"][a]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    labels = ["u1 stance knee", "u2 stance hip pitch", "u3 stance hip roll", "u4 swing hip roll", "u5 swing hip pitch",
              "u6 swing knee"]
    for i in range(6):
        ax.plot(t, rec[f"u{i + 1}"][a:b], lw=1, label=labels[i])
    ax.axhline(umax, color="r", ls="--", lw=1)
    ax.axhline(-umax, color="r", ls="--", lw=1, label=r"$\pm u^{max}$")
    imp = ranges[-2][0]
    ax.axvline(rec["t"][imp] - rec["t"][a], color="k", ls=":", lw=1, label="impact")
    ax.set_xlabel("time [s] (two steps on the orbit)")
    ax.set_ylabel("torque [N m]")
    mark_fall(ax, summary)
    ax.set_title("Joint torques from the MPC (Fig. 3, top right): " + config_label(summary, run), fontsize=10)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))  # beside the plot, over no data
    ax.grid(alpha=0.3)
    save(fig, run, "torques.png")


def com_height(rec, run, z0, summary):
    ranges = step_ranges(rec)
    a = ranges[-5][0] if len(ranges) >= 5 else 0
    t = rec["t"][a:]
    fig, axs = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    axs[0].plot(t, rec["zc"][a:], lw=1)
    axs[0].axhline(z0, color="k", ls="--", lw=0.8, label=r"$z_0$")
    axs[0].set_ylabel(r"$z_c$ [m]")
    axs[0].legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    axs[1].plot(t, rec["zc_dot"][a:], lw=1, label=r"$\dot z_c$")
    axs[1].plot(t, rec["zc_dot_target"][a:], "r--", lw=0.8, label=r"target of [PA eq. 23]")
    for s, _ in ranges[-4:]:
        axs[0].axvline(rec["t"][s], color="k", ls=":", lw=0.6)
        axs[1].axvline(rec["t"][s], color="k", ls=":", lw=0.6)
    axs[1].set_ylabel(r"$\dot z_c$ [m/s]")
    axs[1].set_xlabel("time [s]")
    axs[1].legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    axs[0].set_title("Vertical COM (Fig. 3, bottom right); dotted: impacts\n" + config_label(summary, run), fontsize=10)
    for ax in axs:
        ax.grid(alpha=0.3)
        mark_fall(ax, summary)
    save(fig, run, "com_height.png")


def movie(rec, run, seconds=4.0, fps=25):
    names = ["stance_foot", "stance_knee", "stance_hip", "swing_hip", "swing_knee", "swing_foot", "torso_top", "com"]
    P = {n: np.stack([rec[n + "_x"], rec[n + "_y"], rec[n + "_z"]], axis=1) for n in names}
    t = rec["t"]
    t_end = t[-1]
    t0 = max(t[0], t_end - seconds)
    frames = np.searchsorted(t, np.arange(t0, t_end, 1.0 / fps))
    fig = plt.figure(figsize=(6, 5))
    ax = fig.add_subplot(111, projection="3d")

    def draw(i):
        ax.cla()
        k = frames[i]
        c = P["com"][k]
        ax.set_xlim(c[0] - 0.6, c[0] + 0.6)
        ax.set_ylim(c[1] - 0.6, c[1] + 0.6)
        ax.set_zlim(0, 1.2)
        # Ground as grid lines (matplotlib's 3D surfaces hide lines that are in front of them).
        for g in np.arange(math.floor((c[0] - 0.6) * 5) / 5, c[0] + 0.6, 0.2):
            ax.plot([g, g], [c[1] - 0.6, c[1] + 0.6], [0, 0], color="0.75", lw=0.6)
        for g in np.arange(math.floor((c[1] - 0.6) * 5) / 5, c[1] + 0.6, 0.2):
            ax.plot([c[0] - 0.6, c[0] + 0.6], [g, g], [0, 0], color="0.75", lw=0.6)
        hip_mid = 0.5 * (P["stance_hip"][k] + P["swing_hip"][k])
        chain = [P["stance_foot"][k], P["stance_knee"][k], P["stance_hip"][k], P["swing_hip"][k], P["swing_knee"][k],
                 P["swing_foot"][k]]
        ch = np.array(chain)
        ax.plot(ch[:3, 0], ch[:3, 1], ch[:3, 2], "b-", lw=3, label="stance leg")
        ax.plot(ch[3:, 0], ch[3:, 1], ch[3:, 2], "g-", lw=3, label="swing leg")
        ax.plot(ch[2:4, 0], ch[2:4, 1], ch[2:4, 2], "k-", lw=3)
        tt = np.array([hip_mid, P["torso_top"][k]])
        ax.plot(tt[:, 0], tt[:, 1], tt[:, 2], "k-", lw=6)
        ax.scatter(*P["stance_foot"][k], color="r", s=40, label="stance pivot")
        ax.scatter(*c, color="m", s=40, label="COM")
        ax.plot([c[0], c[0]], [c[1], c[1]], [0, c[2]], "m:", lw=1)
        ax.set_title(f"Pivot on ODE  t = {t[k]:.2f} s  step {int(rec['step'][k])}")
        ax.scatter(*P["swing_foot"][k], color="g", s=15)
        ax.view_init(elev=12, azim=-70)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        if i == 0:
            ax.legend(loc="upper left", fontsize=7)

    anim = animation.FuncAnimation(fig, draw, frames=len(frames))
    path = os.path.join(run, "walk.gif")
    anim.save(path, writer=animation.PillowWriter(fps=fps))
    plt.close(fig)
    print(f"  wrote {path} ({len(frames)} frames)")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("more", nargs="*", help="further runs overlaid on postimpact.png (e.g. perturbed starts)")
    ap.add_argument("--z0", type=float, default=0.7)
    ap.add_argument("--umax", type=float, default=250.0)
    ap.add_argument("--no-movie", action="store_true")
    ap.add_argument("--last", type=float, default=300.0,
                    help="from a recording.mcap: only the last S simulated seconds (0: all; default 300)")
    a = ap.parse_args()
    has_ticks = any(os.path.exists(os.path.join(a.run, f)) for f in ("recording.csv", "recording.mcap"))
    if not has_ticks and os.path.exists(os.path.join(a.run, "steps.csv")):  # a monitor's run: per-step figures only
        s = np.loadtxt(os.path.join(a.run, "steps.csv"), delimiter=",", skiprows=1, ndmin=2)
        with open(os.path.join(a.run, "steps.csv")) as f:
            sn = next(csv.reader(f))
        print(f"pivot plot: {a.run} (steps.csv only, {len(s)} steps)")
        summary = {}
        if os.path.exists(os.path.join(a.run, "summary.json")):
            with open(os.path.join(a.run, "summary.json")) as f:
                summary = json.load(f)
        speed_per_step({n: s[:, i] for i, n in enumerate(sn)}, a.run, summary)
        return
    rec, steps, summary = load(a.run, a.last)
    print(f"pivot plot: {a.run} ({len(rec['t'])} ticks, {int(rec['step'][-1])} steps)")
    phase_space(rec, a.run, a.z0, summary)
    runs = [(a.run, rec, steps, summary)]
    for r in a.more:
        rr, ss, su = load(r, a.last)
        runs.append((r, rr, ss, su))
    postimpact(runs, a.run)
    speed_per_step(steps, a.run, summary)
    orbits(rec, a.run, summary)
    torques(rec, a.run, a.umax, summary)
    com_height(rec, a.run, a.z0, summary)
    if os.path.exists(os.path.join(a.run, "latency_histogram.csv")):  # a stack run: its sensor->command latency
        import latency_figure
        print("pivot plot:", latency_figure.draw([(os.path.basename(os.path.normpath(a.run)), a.run)],
                                                 os.path.join(a.run, "latency.png")))
    if not a.no_movie:
        movie(rec, a.run)


if __name__ == "__main__":
    main()
