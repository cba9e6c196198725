#!/usr/bin/python3
"""pivot speeds: the commanded speeds at which the robot walks (--steps steps with no fall, the last 10
advancing along x at half the commanded speed or more: a walk that turned away does not count). For each LIP speed V
(pivot sim --speed V: L_y* and L_y- scaled together, gait_speed.hpp) one walk of --steps steps
from the nominal initial state in the one-process wiring, and where it walks the Poincare
analysis at that speed (pivot poincare --speed V). Writes DIR/speed_sweep.json and
DIR/speed_sweep.png (measured speed, max|lambda|, peak torque per commanded speed); prints a
line per speed as it finishes. Runs --jobs speeds at a time (default: all cores)."""
import argparse
import concurrent.futures as cf
import csv
import json
import os
import subprocess
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def one_speed(bin_dir, out, v, steps, controller, plant, contact=None):
    d = os.path.join(out, f"v{v:.2f}")
    os.makedirs(d, exist_ok=True)
    r = {"lip_speed_mps": v}
    contact_args = ["--contact", contact] if contact else []
    sim = subprocess.run([os.path.join(bin_dir, "pivot_sim"), "--speed", f"{v}", "--steps", str(steps), "--controller", controller,
                          "--plant", plant, *contact_args, "--quiet", "--no-recording", "--out", d], capture_output=True, text=True)
    if sim.returncode == 3:  # a configuration error: e.g. a speed the LIP cannot reach
        r.update(walks=False, reason=(sim.stderr.strip().splitlines() or ["configuration error"])[-1])
        return r
    with open(os.path.join(d, "summary.json")) as f:
        s = json.load(f)
    rows = list(csv.DictReader(open(os.path.join(d, "steps.csv"))))
    r.update(walks=not s["fallen"] and s["steps"] >= steps, steps=s["steps"], reason=s.get("fall_reason", ""),
             max_abs_torque_nm=s["max_abs_torque_nm"], min_normal_force_n=s["min_normal_force_n"], stance_off_ground_s=s.get("stance_foot_off_ground_s", 0),
             slip_distance_m=s.get("slip_distance_m", 0), contact=s.get("contact", "pinned"),
             max_friction_ratio=s["max_friction_ratio"])
    last = rows[-11:]
    if len(last) >= 3:
        dx = float(last[-1]["pivot_x"]) - float(last[0]["pivot_x"])
        dt = sum(float(x["period"]) for x in last[1:])
        r["measured_speed_mps"] = dx / dt if dt > 0 else None
        r["step_period_s"] = dt / (len(last) - 1)
        r["step_length_m"] = dx / (len(last) - 1)
    # A walk that turned away (no heading control: the last 10 steps advancing along x at less
    # than half the commanded speed, e.g. -0.45 m/s after a 100 deg turn) does not walk at v.
    if r["walks"] and not (r.get("measured_speed_mps") is not None and r["measured_speed_mps"] >= 0.5 * v):
        r.update(walks=False, turned_away=True,
                 reason=f"turned away: the last 10 steps advanced along x at {r.get('measured_speed_mps') or 0:.2f} m/s")
    if r["walks"]:
        # Peak torque on the orbit (the last 20 steps), beside the run's peak (start-up included).
        r["orbit_max_abs_torque_nm"] = max(float(x["max_abs_u"]) for x in rows[-20:])
        # The orbit's period (1, or 2 when left and right steps differ) and an empirical
        # contraction: the geometric mean ratio, per step, of the post-impact state's (x_c, y_c,
        # L_x, L_y) distance to the final state of the same parity, from step 2 while above 1e-6.
        post = [[float(x[k]) for k in ("xc", "yc", "lx", "ly")] for x in rows]
        gap = lambda a, b: max(abs(x - y) for x, y in zip(a, b))
        r["orbit_period"] = 1 if gap(post[-1], post[-2]) < 1e-6 else 2 if gap(post[-1], post[-3]) < 1e-6 else None
        last = len(post) - 1
        dist = [gap(post[k], post[last if (last - k) % 2 == 0 else last - 1]) for k in range(len(post) - 4)]
        n = 1
        while n + 1 < len(dist) and dist[n + 1] > 1e-6:
            n += 1
        r["empirical_rate"] = (dist[n] / dist[1]) ** (1.0 / (n - 1)) if n >= 3 and dist[1] > 0 else None
        r["settled_distance"] = dist[-1] if dist else None
        if r["contact"] != "pinned":  # the 16-number section holds no contact state (docs/robot.md)
            r["max_abs_eig"] = None
            return r
        # delta 1e-6: at the low speeds the default 1e-4 straddles a switch of the QP's active set
        # (a kink of the step map) and gives eigenvalues the walk itself does not show.
        p = subprocess.run([os.path.join(bin_dir, "pivot_poincare"), "--speed", f"{v}", "--controller", controller, "--plant", plant,
                            *contact_args, "--out", d, "--delta", "1e-6"],
                           capture_output=True, text=True)
        pj = os.path.join(d, "poincare.json")
        if os.path.exists(pj):  # written also when the Jacobian's eigenvalues leave the unit circle
            with open(pj) as f:
                pj_doc = json.load(f)
                r["max_abs_eig"] = pj_doc["max_abs_eig"]
    return r


def figure(doc, path):
    rs = doc["speeds"]
    ok = [r for r in rs if r.get("walks")]
    bad = [r for r in rs if not r.get("walks")]
    fig, axs = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    v = [r["lip_speed_mps"] for r in ok]
    axs[0].plot(v, [r.get("measured_speed_mps") for r in ok], "o-", color="k", label="walks")
    axs[0].plot([min(v + [0.3]), max(v + [1.5])], [min(v + [0.3]), max(v + [1.5])], ":", color="0.5", lw=0.8, label="measured = LIP")
    for r in bad:
        for ax in axs:
            ax.axvline(r["lip_speed_mps"], color="tab:red", alpha=0.25, lw=6)
    axs[0].plot([], [], color="tab:red", alpha=0.25, lw=6, label="falls (or turns away)")
    axs[0].set_ylabel("measured speed [m/s]")
    axs[0].legend(fontsize=8, loc="upper left")
    axs[1].plot(v, [r.get("max_abs_eig") if r.get("max_abs_eig") is not None else float("nan") for r in ok], "o-", color="tab:blue", label=r"max$|\lambda|$, Jacobian by central differences")
    axs[1].plot(v, [r.get("empirical_rate") or float("nan") for r in ok], "s--", color="tab:green", ms=4,
                label="step-to-step contraction seen in the walk")
    axs[1].axhline(1, color="tab:red", lw=0.8)
    axs[1].set_ylabel("stability")
    axs[1].set_yscale("log")
    axs[1].legend(fontsize=8)
    axs[2].plot(v, [r["max_abs_torque_nm"] for r in ok], "o-", color="tab:orange", label="peak |u| of the run (start included)")
    axs[2].plot(v, [r.get("orbit_max_abs_torque_nm", float("nan")) for r in ok], "s--", color="tab:brown", ms=4,
                label="peak |u| on the orbit (last 20 steps)")
    axs[2].axhline(250, color="tab:red", lw=0.8, ls="--", label="limit 250 N m")
    axs[2].set_ylabel("peak |u| [N m]")
    if ok and all(r.get("orbit_max_abs_torque_nm", 0) >= 249.999 for r in ok):
        axs[2].set_title("the torque bound is reached in every step of the orbit at every speed", fontsize=9)
    for r in ok:
        if r.get("orbit_period") == 2:
            # beside max|lambda|, or on frictional ground (none computed) beside the walk's contraction
            y = r.get("max_abs_eig") if r.get("max_abs_eig") is not None else (r.get("empirical_rate") or 1)
            axs[1].annotate("2", (r["lip_speed_mps"], y), textcoords="offset points", xytext=(0, 6),
                            ha="center", fontsize=7, color="tab:blue")
    axs[1].set_title("numbers: orbits of period 2 (left and right steps differ)" if any(r.get("max_abs_eig") is not None for r in ok)
                     else "max|λ| not computed: frictional ground (the Poincaré section holds no contact state)", fontsize=9)
    axs[2].set_xlabel("commanded (LIP) speed [m/s]")
    axs[2].legend(fontsize=8)
    for ax in axs:
        ax.grid(alpha=0.3)
    contact = next((r.get("contact") for r in doc["speeds"] if r.get("contact")), "pinned")
    axs[0].set_title(f"Speed range, ODE {contact} ({os.path.basename(doc['controller'])}, {doc['steps']} steps from the nominal start)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=None)
    ap.add_argument("--from", dest="lo", type=float, default=0.3)
    ap.add_argument("--to", dest="hi", type=float, default=1.6)
    ap.add_argument("--step", type=float, default=0.1)
    ap.add_argument("--steps", type=int, default=60, help="steps per walk")
    ap.add_argument("--controller", default="controller.yaml")
    ap.add_argument("--plant", default="plant.yaml", help="the plant.yaml whose physics the walks use (e.g. contact: frictional)")
    ap.add_argument("--contact", choices=("pinned", "frictional"), help="the ODE plant's foot contact, over the plant file's")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    a = ap.parse_args()
    if a.step <= 0 or a.hi < a.lo or a.steps < 12 or a.jobs < 1:
        print("pivot speeds: needs --from <= --to, --step > 0, --steps >= 12, --jobs >= 1", file=sys.stderr)
        return 2
    out = a.out or os.path.join(ROOT, "run", time.strftime("speeds-%Y%m%d-%H%M%S"))
    os.makedirs(out, exist_ok=True)
    bin_dir = os.path.join(os.environ.get("PIVOT_BUILD_DIR", os.path.join(ROOT, "build")), "bin")
    n = int(round((a.hi - a.lo) / a.step)) + 1
    speeds = [round(a.lo + i * a.step, 3) for i in range(n)]
    print(f"pivot speeds: {len(speeds)} speeds {speeds[0]}..{speeds[-1]} m/s, {a.steps} steps each, {a.jobs} at a time -> {out}")
    t0 = time.monotonic()
    results = {}
    with cf.ThreadPoolExecutor(a.jobs) as pool:
        futs = {pool.submit(one_speed, bin_dir, out, v, a.steps, a.controller, a.plant, a.contact): v for v in speeds}
        for k, f in enumerate(cf.as_completed(futs), 1):
            r = f.result()
            results[r["lip_speed_mps"]] = r
            what = (f"walks at {r.get('measured_speed_mps', 0):.3f} m/s, max|lambda| {r.get('max_abs_eig') if r.get('max_abs_eig') is not None else float('nan'):.3f}, "
                    f"period {r.get('orbit_period')}, contraction {r.get('empirical_rate') or float('nan'):.3f}, peak |u| on the orbit "
                    f"{r.get('orbit_max_abs_torque_nm', float('nan')):.0f} N m") if r["walks"] else f"{'does not walk' if r.get('turned_away') else 'falls'}: {r.get('reason')} ({r.get('steps', 0)} steps)"
            print(f"  [{k:2d}/{len(speeds)}] {r['lip_speed_mps']:.2f} m/s: {what}   ({time.monotonic() - t0:.0f} s)", flush=True)
    doc = {"controller": a.controller, "plant": a.plant, "contact": a.contact or "the plant file's", "steps": a.steps, "speeds": [results[v] for v in speeds]}
    # The walking range is the longest run of neighbouring speeds that all walk; a speed that walks
    # beyond a fall (1.3 m/s past a fall at 1.2) is listed apart, not folded into the range.
    runs, run = [], []
    for r in doc["speeds"]:
        if r["walks"]:
            run.append(r["lip_speed_mps"])
        elif run:
            runs.append(run)
            run = []
    if run:
        runs.append(run)
    best = max(runs, key=len) if runs else None
    doc["walking_range_mps"] = [best[0], best[-1]] if best else None
    doc["walks_also_at_mps"] = [v for r in runs if r is not best for v in r]
    with open(os.path.join(out, "speed_sweep.json"), "w") as f:
        json.dump(doc, f, indent=1)
    figure(doc, os.path.join(out, "speed_sweep.png"))
    also = f" (and, past a fall, at {doc['walks_also_at_mps']})" if doc["walks_also_at_mps"] else ""
    print(f"pivot speeds: walks at commanded {doc['walking_range_mps']} m/s{also}; wrote {out}/speed_sweep.json, speed_sweep.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
