#!/usr/bin/python3
"""pivot compare: controllers x grounds x conditions x pushes on the orbit x seeded starts, each
run a `pivot_sim` in one process (no DDS), farmed out to Dask distributed workers.

The work is a list of tasks, each a pure function of its parameters (the simulation is
deterministic), so the JSON is the same on one process, on a local cluster and on many machines;
only the timing members differ. The reduction (success rates, push envelope, basin, cost of
transport, speed error) happens here, after every task has come back, in task order.

  --workers 0         every task in this process, in order (the reference)
  --workers N         a Dask LocalCluster of N single-threaded worker processes on 127.0.0.1
  --cluster ADDRESS   an existing Dask scheduler (dask-scheduler / dask-worker, dask-ssh, dask-mpi);
                      each worker needs this checkout and its build at the same path
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
GROUNDS = ["flat", "slope_up_10", "slope_down_10", "steps_up_5cm", "steps_down_5cm", "friction_patches", "rough_2cm"]
CONDITIONS = {"none": [], "noise_consumer": ["--noise", "noise/consumer.yaml", "--estimator"],
              "delay_5ms": ["--delay-ms", "5"], "delay_10ms": ["--delay-ms", "10"]}
DIRECTIONS = [0, 45, 90, 135, 180, 225, 270, 315]
MAX_IMPULSE = 80.0  # [N s], the largest push tried


def sim_binary():
    build = os.environ.get("PIVOT_BUILD_DIR", os.path.join(ROOT, "build"))
    return os.path.join(build, "bin", "pivot_sim")


def run_sim(args, timeout_s=900):
    """One pivot_sim; its summary.json as a dict, or an error record that names what failed."""
    with tempfile.TemporaryDirectory(prefix="pivot_compare_") as d:
        cmd = [sim_binary(), "--quiet", "--no-recording", "--out", d] + [str(a) for a in args]
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout_s)
        path = os.path.join(d, "summary.json")
        if p.returncode not in (0, 4) or not os.path.exists(path):  # 4: the robot fell (its summary says how)
            return {"error": f"pivot_sim exited {p.returncode}: {(p.stderr or p.stdout).strip()[-300:]}", "command": " ".join(cmd[5:])}
        with open(path) as f:
            return json.load(f)


def walked(s, steps):
    return "error" not in s and not s["fallen"] and s["steps"] >= steps


def task_walk(t):
    """A controller on a ground under a condition: does it walk `steps` steps, and how."""
    args = ["--controller", t["controller"], "--steps", t["steps"]] + CONDITIONS[t["condition"]]
    if t["ground"] != "flat":
        args += ["--terrain", f"terrain/{t['ground']}.yaml"]
    s = run_sim(args)
    if "error" in s:
        return {"error": s["error"]}
    return {"walked": walked(s, t["steps"]), "steps": s["steps"], "fall_reason": s["fall_reason"],
            "speed_mps": s["mean_speed_mps"], "lip_speed_mps": s["lip_speed_mps"],
            "cost_of_transport": s.get("cost_of_transport"), "min_normal_force_n": s["min_normal_force_n"],
            "slip_m_per_step": s["slip_distance_m"] / max(1, s["steps"])}


def task_push(t):
    """The largest impulse below which every impulse tried is survived, pushed at a phase of step
    push_step (on the orbit), in one direction: resolution, 2 resolution, ... up to the first
    failure (or MAX_IMPULSE); 10 steps after the push must walk. The survived set need not be an
    interval (23 N s can fall where 24-27 walk), so a bisection of [0, MAX_IMPULSE] could step over
    a failure (pivot/sim/robustness.hpp scan_largest_passing, the same search without the final
    bisection)."""
    steps = t["push_step"] + 10

    def survives(impulse):
        s = run_sim(["--controller", t["controller"], "--steps", steps,
                     "--push", f"{t['push_step']},{t['phase']},{t['direction']},{impulse:.4f}"])
        if "error" in s:
            raise RuntimeError(s["error"])
        return walked(s, steps)

    lo, runs = 0.0, 0
    while True:
        x = min(lo + t["resolution"], MAX_IMPULSE)
        runs += 1
        if not survives(x):
            return {"impulse_ns": lo, "runs": runs, "capped": False}
        lo = x
        if lo >= MAX_IMPULSE:
            return {"impulse_ns": lo, "runs": runs, "capped": True}


def task_basin(t):
    """A seeded perturbed start (joint velocities +-10 %, torso +-0.03 rad): does it walk."""
    s = run_sim(["--controller", t["controller"], "--steps", t["steps"], "--seed", t["seed"]])
    if "error" in s:
        return {"error": s["error"]}
    return {"walked": walked(s, t["steps"]), "steps": s["steps"]}


def task_poincare(t):
    """max |lambda| of the step-to-step map (pivot_poincare, pinned)."""
    build = os.path.dirname(sim_binary())
    with tempfile.TemporaryDirectory(prefix="pivot_compare_") as d:
        p = subprocess.run([os.path.join(build, "pivot_poincare"), "--controller", t["controller"], "--contact", "pinned",
                            "--out", d], capture_output=True, text=True, timeout=1800)
        path = os.path.join(d, "poincare.json")
        if p.returncode != 0 or not os.path.exists(path):
            return {"error": f"pivot_poincare exited {p.returncode}: {(p.stderr or p.stdout).strip()[-300:]}"}
        with open(path) as f:
            j = json.load(f)
    return {"max_abs_lambda": j.get("max_abs_eig")}


KINDS = {"walk": task_walk, "push": task_push, "basin": task_basin, "poincare": task_poincare}


def run_task(t):
    t0 = time.monotonic()
    try:
        r = KINDS[t["kind"]](t)
    except Exception as e:  # a task that fails is a result that says so, never a lost one
        r = {"error": f"{type(e).__name__}: {e}"}
    return t, r, time.monotonic() - t0, f"{os.uname().nodename}:{os.getpid()}"


def plan_walks(a):
    """The first round: every walk (grounds, conditions) and the step-to-step maps."""
    tasks = []
    for c in a.controllers:
        for g in a.grounds:
            for cond in a.conditions:
                if g != "flat" and cond != "none":
                    continue  # terrain under the nominal condition; noise and delay on flat ground
                tasks.append({"kind": "walk", "controller": c, "ground": g, "condition": cond, "steps": a.steps})
        if a.poincare:
            tasks.append({"kind": "poincare", "controller": c})
    return tasks


def plan_perturbations(a, walks, results):
    """The second round: pushes on the orbit and seeded starts, for each controller that walked
    the flat ground (one that falls there has neither; `skipped` says why)."""
    tasks, skipped = [], {}
    for c in a.controllers:
        flat = next((results[t["id"]] for t in walks if t["controller"] == c and t["kind"] == "walk"
                     and t["ground"] == "flat" and t["condition"] == "none"), None)
        if flat is None or not flat.get("walked"):
            skipped[c] = ("no flat-ground walk in the plan" if flat is None else
                          flat.get("error") or f"falls on flat ground in step {flat['steps']}")
            continue
        for d in a.directions:
            for ph in a.phases:
                tasks.append({"kind": "push", "controller": c, "direction": d, "phase": ph, "push_step": a.push_step,
                              "resolution": a.resolution})
        for seed in range(1, a.seeds + 1):
            tasks.append({"kind": "basin", "controller": c, "seed": seed, "steps": a.basin_steps})
    return tasks, skipped


def load(durations):
    """The work's shape, for a projection to more workers: no run can end before its longest task
    nor before sum / workers."""
    return {"task_seconds_sum": sum(durations), "task_seconds_max": max(durations, default=0)}


class Engine:
    """Where the tasks run: in this process (--workers 0), a LocalCluster on 127.0.0.1 (--workers
    N), or an existing scheduler (--cluster). Progress on stderr as tasks come back."""

    def __init__(self, a):
        self.client = self.cluster = None
        self.results, self.where, self.durations, self.t0, self.total = {}, {}, [], time.monotonic(), 0
        if a.cluster is None and a.workers == 0:
            self.info = {"engine": "serial", "workers": 1}
            return
        from dask.distributed import Client, LocalCluster  # Debian's python3-distributed
        if a.cluster:
            self.client = Client(a.cluster, timeout=30)
        else:
            self.cluster = LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                                        dashboard_address=None, silence_logs=40)
            self.client = Client(self.cluster)
        n = len(self.client.scheduler_info()["workers"])
        self.info = {"engine": "dask.distributed", "workers": n, "scheduler": self.client.scheduler.address}
        print(f"pivot compare: {n} Dask workers ({self.client.scheduler.address})", file=sys.stderr, flush=True)

    def progress(self, t, r, dt, process):
        self.results[t["id"]] = r
        self.where[process] = self.where.get(process, 0) + 1
        self.durations.append(dt)
        what = " ".join(str(t[k]) for k in ("controller", "ground", "condition", "direction", "phase", "seed") if k in t)
        short = r.get("error") or {k: (round(v, 3) if isinstance(v, float) else v) for k, v in r.items()
                                   if k in ("walked", "steps", "impulse_ns", "max_abs_lambda")}
        print(f"pivot compare: [{len(self.results)}/{self.total}] {time.monotonic() - self.t0:6.0f} s  {t['kind']} {what}: "
              f"{short} ({dt:.1f} s)", file=sys.stderr, flush=True)

    def run(self, tasks):
        """Runs the tasks (ids already given); their results land in self.results by id."""
        self.total += len(tasks)
        if self.client is None:
            for t in tasks:
                self.progress(*run_task(t))
            return
        from dask.distributed import as_completed
        # The longest first (the map, a push search of up to MAX_IMPULSE / resolution runs), so no worker idles at the end.
        weight = {"poincare": 0, "push": 1, "walk": 2, "basin": 3}
        order = sorted(tasks, key=lambda t: (weight[t["kind"]], t["id"]))
        futures = [self.client.submit(run_task, t, key=f"pivot-compare-{t['id']}", pure=False) for t in order]
        for f in as_completed(futures):
            self.progress(*f.result())

    def timing(self):
        return dict(self.info, tasks_per_process=self.where, **load(self.durations))

    def close(self):
        if self.client is not None:
            self.client.close()
        if self.cluster is not None:
            self.cluster.close()


def execute(a):
    """Both rounds; the tasks in plan order with their ids, the results by id, what was skipped."""
    engine = Engine(a)
    try:
        walks = plan_walks(a)
        for i, t in enumerate(walks):
            t["id"] = i
        engine.run(walks)
        more, skipped = plan_perturbations(a, walks, engine.results)
        for i, t in enumerate(more):
            t["id"] = len(walks) + i
        engine.run(more)
        return walks + more, engine.results, skipped, engine.timing()
    finally:
        engine.close()


def reduce(tasks, results, skipped, a):
    out = {"skipped": skipped, "controllers": {}, "parameters": {k: getattr(a, k) for k in (
        "controllers", "grounds", "conditions", "steps", "directions", "phases", "push_step", "resolution", "seeds", "basin_steps")}}
    errors = []
    for t in tasks:
        r = results[t["id"]]
        if "error" in r:
            errors.append({"task": {k: v for k, v in t.items() if k != "id"}, "error": r["error"]})
    for c in a.controllers:
        mine = [(t, results[t["id"]]) for t in tasks if t["controller"] == c and "error" not in results[t["id"]]]
        walks = {f"{t['ground']}/{t['condition']}": r for t, r in mine if t["kind"] == "walk"}
        pushes = [dict(direction=t["direction"], phase=t["phase"], **r) for t, r in mine if t["kind"] == "push"]
        basin = [r["walked"] for t, r in mine if t["kind"] == "basin"]
        flat = walks.get("flat/none", {})
        terrain = [r["walked"] for k, r in walks.items() if not k.startswith("flat/")]
        cot = [r["cost_of_transport"] for r in walks.values() if r["walked"] and r.get("cost_of_transport") is not None]
        entry = {
            "walks": walks,
            "terrain_success_rate": sum(terrain) / len(terrain) if terrain else None,
            "push_envelope": pushes,
            "push_min_ns": min((p["impulse_ns"] for p in pushes), default=None),
            "push_mean_ns": sum(p["impulse_ns"] for p in pushes) / len(pushes) if pushes else None,
            "basin_success_rate": sum(basin) / len(basin) if basin else None,
            "basin_starts": len(basin),
            "cost_of_transport_flat": flat.get("cost_of_transport") if flat.get("walked") else None,  # not of a fall
            "speed_error_mps": abs(flat["speed_mps"] - flat["lip_speed_mps"]) if flat.get("walked") else None,
        }
        lam = [r for t, r in mine if t["kind"] == "poincare"]
        if lam:
            entry["max_abs_lambda"] = lam[0].get("max_abs_lambda")
        out["controllers"][c] = entry
    out["errors"] = errors
    return out


def fmt(v, digits=2, unit=""):
    if v is None:
        return "–"
    if isinstance(v, bool):
        return "yes" if v else "no"
    return f"{v:.{digits}f}{unit}"


def table(res, a):
    cs = a.controllers
    lines = ["| | " + " | ".join(cs) + " |", "|---|" + "---|" * len(cs)]

    def row(name, f):
        lines.append(f"| {name} | " + " | ".join(f(res["controllers"][c]) for c in cs) + " |")

    for g in a.grounds:
        for cond in a.conditions:
            if g != "flat" and cond != "none":
                continue
            key = f"{g}/{cond}"

            def walk_cell(e, key=key):
                w = e["walks"].get(key)
                if w is None:
                    return "error"
                return f"{a.steps} steps" if w["walked"] else f"falls in step {w['steps']}"
            row(f"{g}{'' if cond == 'none' else ', ' + cond}", walk_cell)
    row("terrain success", lambda e: fmt(e["terrain_success_rate"] and 100 * e["terrain_success_rate"], 0, " %"))
    def unless_skipped(f):
        def cell(e):
            c = next(k for k, v in res["controllers"].items() if v is e)
            return f"not run ({res['skipped'][c]})" if c in res["skipped"] else f(e)
        return cell
    row(f"push envelope, step {a.push_step}: min / mean [N s]",
        unless_skipped(lambda e: f"{fmt(e['push_min_ns'], 1)} / {fmt(e['push_mean_ns'], 1)}"))
    row("basin: seeded starts that walk",
        unless_skipped(lambda e: f"{fmt(e['basin_success_rate'] and 100 * e['basin_success_rate'], 0, ' %')} of {e['basin_starts']}"))
    row("cost of transport (flat)", lambda e: fmt(e["cost_of_transport_flat"], 3))
    row("speed error vs the LIP speed [m/s]", lambda e: fmt(e["speed_error_mps"], 3))
    if a.poincare:
        row("max \\|λ\\| (pinned)", lambda e: fmt(e.get("max_abs_lambda"), 3))
    return "\n".join(lines) + "\n"


def figure(res, a, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig = plt.figure(figsize=(11, 4.8))
    ax = fig.add_subplot(1, 2, 1, projection="polar")
    for c in a.controllers:
        worst = {}
        for p in res["controllers"][c]["push_envelope"]:  # the envelope: the least over the phases, per direction
            worst[p["direction"]] = min(worst.get(p["direction"], math.inf), p["impulse_ns"])
        pts = sorted(worst.items())
        if not pts:
            continue
        th = [math.radians(d) for d, _ in pts] + [math.radians(pts[0][0])]
        r = [v for _, v in pts] + [pts[0][1]]
        ax.plot(th, r, marker="o", label=c)
    phases = ", ".join(f"{p:g}" for p in a.phases)
    ax.set_title(f"push survived at step {a.push_step} [N s], the least over phases {phases}\n(0° forward, 90° left; "
                 f"ODE, frictional)", fontsize=10)
    ax.set_theta_zero_location("N")
    ax.set_rlabel_position(112.5)  # the radial labels between two directions
    ax.set_rticks([10, 20, 30, 40, 50, 60])
    ax.legend(loc="lower left", bbox_to_anchor=(-0.25, -0.15), fontsize=8)
    ax2 = fig.add_subplot(1, 2, 2)
    keys = [f"{g}/{c}" for g in a.grounds for c in a.conditions if g == "flat" or c == "none"]
    import numpy as np
    m = np.zeros((len(a.controllers), len(keys)))
    for i, c in enumerate(a.controllers):
        for j, k in enumerate(keys):
            w = res["controllers"][c]["walks"].get(k)
            m[i, j] = (w["steps"] / a.steps) if w else np.nan
    im = ax2.imshow(m, vmin=0, vmax=1, cmap="RdYlGn", aspect="auto")
    ax2.set_xticks(range(len(keys)))
    ax2.set_xticklabels([k.replace("/none", "").replace("flat/", "flat, ") for k in keys], rotation=40, ha="right", fontsize=8)
    ax2.set_yticks(range(len(a.controllers)))
    ax2.set_yticklabels(a.controllers)
    for i in range(m.shape[0]):
        for j in range(m.shape[1]):
            ax2.text(j, i, "–" if np.isnan(m[i, j]) else f"{int(round(m[i, j] * a.steps))}", ha="center", va="center", fontsize=8)
    ax2.set_title(f"steps walked of {a.steps}, ODE, frictional (the controller is not told the ground)", fontsize=10)
    fig.colorbar(im, ax=ax2, fraction=0.03)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main():
    ap = argparse.ArgumentParser(prog="pivot compare", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=os.path.join(ROOT, "run", time.strftime("compare-%Y%m%d-%H%M%S")))
    ap.add_argument("--controllers", default="default,paper,alip_footstep", help="comma-separated controller names or files")
    ap.add_argument("--grounds", default=",".join(GROUNDS), help="flat and terrain/NAME.yaml names")
    ap.add_argument("--conditions", default=",".join(CONDITIONS), help="on flat ground: " + ", ".join(CONDITIONS))
    ap.add_argument("--steps", type=int, default=100, help="steps each walk must make")
    ap.add_argument("--directions", default=",".join(map(str, DIRECTIONS)), help="push directions [deg], 0 forward, 90 left")
    ap.add_argument("--phases", default="0.5", help="push phases of the step period after impact")
    ap.add_argument("--push-step", type=int, default=20, help="the push comes in this step: on the converged orbit")
    ap.add_argument("--resolution", type=float, default=2.5, help="push impulses tried this far apart, up to the first failure [N s]")
    ap.add_argument("--seeds", type=int, default=100, help="seeded perturbed starts (the basin)")
    ap.add_argument("--basin-steps", type=int, default=25)
    ap.add_argument("--poincare", action="store_true", help="also max |lambda| of each controller's step-to-step map (pinned)")
    ap.add_argument("--workers", type=int, default=2, help="0: serial in this process; N: a local Dask cluster of N workers")
    ap.add_argument("--cluster", default=None, metavar="ADDRESS", help="an existing Dask scheduler, e.g. tcp://127.0.0.1:8786")
    ap.add_argument("--replot", default=None, metavar="DIR", help="no runs: table.md and compare.png again from DIR/compare.json")
    a = ap.parse_args()
    if a.replot:
        with open(os.path.join(a.replot, "compare.json")) as f:
            res = json.load(f)
        for k, v in res["parameters"].items():
            setattr(a, k, v)
        a.poincare = any("max_abs_lambda" in e for e in res["controllers"].values())
        with open(os.path.join(a.replot, "table.md"), "w") as f:
            f.write(table(res, a))
        figure(res, a, os.path.join(a.replot, "compare.png"))
        print(table(res, a))
        return 0
    a.controllers = [c for c in a.controllers.split(",") if c]
    a.grounds = [g for g in a.grounds.split(",") if g]
    a.conditions = [c for c in a.conditions.split(",") if c]
    a.directions = [int(d) for d in a.directions.split(",") if d]
    a.phases = [float(p) for p in a.phases.split(",") if p]
    for c in a.conditions:
        if c not in CONDITIONS:
            ap.error(f"unknown condition '{c}' (one of {', '.join(CONDITIONS)})")
    for g in a.grounds:
        if g != "flat" and not os.path.exists(os.path.join(ROOT, "deploy", "config", "terrain", g + ".yaml")):
            ap.error(f"unknown ground '{g}': no deploy/config/terrain/{g}.yaml")
    if a.workers < 0 or a.seeds < 0 or a.steps <= 0:
        ap.error("--workers and --seeds must be >= 0, --steps > 0")
    if not os.path.exists(sim_binary()):
        ap.error(f"{sim_binary()} not found (deploy/pivot build)")
    os.makedirs(a.out, exist_ok=True)
    t0 = time.monotonic()
    tasks, results, skipped, engine = execute(a)
    res = reduce(tasks, results, skipped, a)
    wall = time.monotonic() - t0
    with open(os.path.join(a.out, "compare.json"), "w") as f:
        json.dump(res, f, indent=1, sort_keys=True)
        f.write("\n")
    with open(os.path.join(a.out, "timing.json"), "w") as f:  # apart: compare.json is the same on any engine
        json.dump(dict(engine, tasks=len(tasks), wall_seconds=wall), f, indent=1)
        f.write("\n")
    with open(os.path.join(a.out, "table.md"), "w") as f:
        f.write(table(res, a))
    if res["controllers"] and any(e["push_envelope"] for e in res["controllers"].values()):
        figure(res, a, os.path.join(a.out, "compare.png"))
    print(table(res, a))
    print(f"pivot compare: {len(tasks)} tasks in {wall:.0f} s on {engine['workers']} worker(s) ({engine['engine']}); "
          f"{len(res['errors'])} failed; {a.out}/compare.json, table.md, compare.png", file=sys.stderr)
    return 1 if res["errors"] else 0


if __name__ == "__main__":
    sys.exit(main())
