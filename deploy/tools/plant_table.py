#!/usr/bin/python3
"""plant_table.py DIR... : one row per walk recorded over DDS (`pivot tap record ... GroundTruth
MpcDiagnostics`, then `pivot tap export FILE --csv DIR`), measured the same way whichever plant
published it: steps, speed, period, the stance foot's normal force and friction ratio, time off
the ground, slip, QP solve times. Prints a Markdown table and writes DIR/plant_row.json."""
import csv
import json
import math
import os
import sys


def quantile(xs, q):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(q * len(xs)))] if xs else float("nan")


def row(d):
    g = list(csv.DictReader(open(os.path.join(d, "GroundTruth.csv"))))
    if not g:
        raise SystemExit(f"{d}: no GroundTruth samples")
    model = g[-1]["contact_model"]
    steps = int(g[-1]["step_index"])
    fallen = any(x["fallen"] == "true" for x in g)
    t = [float(x["sim_time"]) for x in g]
    starts = [t[i] for i in range(1, len(g)) if g[i]["step_index"] != g[i - 1]["step_index"]]
    periods = [b - a for a, b in zip(starts, starts[1:])][-50:]
    # Speed: the COM's horizontal path from the first to the last impact.
    i0 = next(i for i in range(1, len(g)) if g[i]["step_index"] != g[i - 1]["step_index"])
    path, prev = 0.0, None
    for x in g[i0:]:
        p = (float(x["com_position.x"]), float(x["com_position.y"]))
        if prev:
            path += math.hypot(p[0] - prev[0], p[1] - prev[1])
        prev = p
    dist = math.hypot(float(g[-1]["com_position.x"]) - float(g[i0]["com_position.x"]),
                      float(g[-1]["com_position.y"]) - float(g[i0]["com_position.y"]))
    fn, ratio, off, slip = [], [], 0, 0.0
    for k in range(i0, len(g)):  # from the first impact: the reset sample and the held ticks carry no walk
        x = g[k]
        st = 0 if x["stance"] == "LEG_RIGHT" else 1
        f = [float(x[f"feet[{st}].force.{a}"]) for a in "xyz"]
        if x["step_index"] != g[k - 1]["step_index"]:
            continue  # the sample that ends at an impact: the ODE pin reports the impact impulse there, not a contact force
        fn.append(f[2])
        if f[2] > 50:
            ratio.append(math.hypot(f[0], f[1]) / f[2])
        if x[f"feet[{st}].contact"] != "true":
            off += 1
        else:
            slip += math.hypot(float(x[f"feet[{st}].velocity.x"]), float(x[f"feet[{st}].velocity.y"])) * (t[k] - t[k - 1])
    qp = []
    mp = os.path.join(d, "MpcDiagnostics.csv")
    if os.path.exists(mp):
        qp = [float(x["solve_time_us"]) * 1e-3 for x in csv.DictReader(open(mp))]
    return {"dir": d, "plant": model, "steps": steps, "fallen": fallen, "sim_s": round(t[-1], 2),
            "speed_mps": round(dist / (t[-1] - t[i0]), 3), "path_speed_mps": round(path / (t[-1] - t[i0]), 3),
            "period_s": round(sum(periods) / len(periods), 4) if periods else None,
            "min_fn_n": round(min(fn), 1), "fn_p01_n": round(quantile(fn, 0.01), 1),
            "max_ft_over_fn": round(max(ratio), 3) if ratio else None,
            "stance_off_ground_pct": round(100.0 * off / (len(g) - i0), 2), "slip_m_per_step": round(slip / max(1, steps), 4),
            "qp_ms_p50": round(quantile(qp, 0.5), 4) if qp else None, "qp_ms_p99": round(quantile(qp, 0.99), 4) if qp else None}


def main():
    if len(sys.argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    rows = [row(d) for d in sys.argv[1:]]
    keys = list(rows[0])[1:]
    print("| " + " | ".join(keys) + " |")
    print("|" + "---|" * len(keys))
    for r in rows:
        print("| " + " | ".join(str(r[k]) for k in keys) + " |")
        with open(os.path.join(r["dir"], "plant_row.json"), "w") as f:
            json.dump(r, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
