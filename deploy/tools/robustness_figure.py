#!/usr/bin/env python3
"""Figures of a robustness.json (pivot robustness): DIR/push_envelope.png, a polar plot of the
largest recovered push impulse per direction, one curve per step phase, one panel per
controller configuration; DIR/model_error.png, each parameter's tolerated plant-only error in
both directions, the configurations side by side. Prints the tables it draws."""
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def label(c):
    return os.path.splitext(os.path.basename(c["controller"]))[0]


def push_figure(doc, out):
    confs = [c for c in doc["configurations"] if c["pushes"]]
    if not confs:
        return None
    vmax = max(p["recovered_ns"] for c in confs for p in c["pushes"] if p) or 1
    fig, axes = plt.subplots(1, len(confs), subplot_kw={"projection": "polar"}, figsize=(5.2 * len(confs), 5.6))
    axes = [axes] if len(confs) == 1 else list(axes)
    for ax, c in zip(axes, confs):
        phases = sorted({p["phase"] for p in c["pushes"] if p})
        for ph in phases:
            pts = sorted((p["direction_deg"], p["recovered_ns"]) for p in c["pushes"] if p and p["phase"] == ph)
            th = [math.radians(d) for d, _ in pts] + [math.radians(pts[0][0])]
            r = [v for _, v in pts] + [pts[0][1]]
            ax.plot(th, r, marker="o", ms=3.5, label=f"phase {ph:.2f}")
        ax.set_theta_zero_location("N")  # forward up
        ax.set_theta_direction(1)        # counter-clockwise: 90 deg = the robot's left
        ax.set_rlim(0, vmax * 1.1)
        ax.set_rlabel_position(157.5)  # the impulse scale between 135 deg and back, off the curves' tips
        ax.set_thetagrids(range(0, 360, 45), ["fwd", "45", "left", "135", "back", "225", "right", "315"])
        ax.set_title(f"{label(c)}: every push up to it recovered [N s]" if "grid_ns" in doc["push"]
                     else f"{label(c)}: largest recovered push [N s] (bisection)", pad=14, fontsize=11)
    axes[-1].legend(loc="upper left", bbox_to_anchor=(1.05, 1.0), fontsize=9, title="step phase")
    p = doc["push"]
    fig.suptitle(f"ODE, {doc.get('contact', 'pinned')}: torso push, {p['duration_s']} s, in the right stance after "
                 f"{p.get('step', 2)} impacts;\n{'pushes tried ' + str(p['grid_ns']) + ' N s apart; ' if 'grid_ns' in p else ''}recovered = "
                 f"{p['recover_steps']} more steps{' inside the friction cone' if p.get('friction_cone') else ' with no fall'}",
                 fontsize=10, y=0.1)
    fig.tight_layout(rect=(0, 0.12, 1, 1))
    path = os.path.join(out, "push_envelope.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def model_figure(doc, out):
    confs = [c for c in doc["configurations"] if c["model_errors"]]
    if not confs:
        return None
    params = []
    for c in confs:
        for m in c["model_errors"]:
            if m and m["parameter"] not in params:
                params.append(m["parameter"])
    fig, ax = plt.subplots(figsize=(9, 0.55 * len(params) * len(confs) + 1.6))
    h = 0.8 / len(confs)
    colors = ["tab:blue", "tab:orange", "tab:green", "tab:red"]
    mx = doc["model_error"]["max_error"]
    for k, c in enumerate(confs):
        for i, name in enumerate(params):
            y = i + (k - (len(confs) - 1) / 2) * h
            for m in c["model_errors"]:
                if not m or m["parameter"] != name:
                    continue
                v = 100 * m["tolerated"] * m["sign"]
                ax.barh(y, v, height=h * 0.9, color=colors[k % len(colors)], label=label(c) if (i == 0 and m["sign"] > 0) else None)
                txt = f"{'≥' if m['beyond_range'] else ''}{abs(v):.0f} %"
                ax.text(v + (1.5 if v >= 0 else -1.5), y, txt, va="center", ha="left" if v >= 0 else "right", fontsize=8)
    ax.set_yticks(range(len(params)))
    ax.set_yticklabels(params)
    ax.axvline(0, color="k", lw=0.8)
    ax.set_xlim(-100 * mx * 1.25, 100 * mx * 1.25)
    ax.set_xlabel("plant-only parameter error walked [%] (controller keeps robot.yaml)")
    ax.invert_yaxis()
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.09), ncol=len(confs), fontsize=9, frameon=False)
    ax.set_title(f"ODE, {doc.get('contact', 'pinned')}: tolerated model error, {doc['model_error']['steps']} steps with no fall "
                 f"(range ±{100 * mx:.0f} %)", fontsize=11)
    fig.tight_layout()
    path = os.path.join(out, "model_error.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def tables(doc):
    for c in doc["configurations"]:
        print(f"\n{label(c)} ({c['controller']})")
        if c["pushes"]:
            phases = sorted({p["phase"] for p in c["pushes"] if p})
            dirs = sorted({p["direction_deg"] for p in c["pushes"] if p})
            print("  push [N s]  " + " ".join(f"{d:>6.0f}" for d in dirs) + "   (direction, deg; 0 forward, 90 left)")
            for ph in phases:
                row = {p["direction_deg"]: p["recovered_ns"] for p in c["pushes"] if p and p["phase"] == ph}
                print(f"  phase {ph:.2f}  " + " ".join(f"{row.get(d, float('nan')):6.1f}" for d in dirs))
        for m in c["model_errors"]:
            if m:
                print(f"  {m['parameter']:<18} {'+' if m['sign'] > 0 else '-'}{100 * m['tolerated']:5.1f} %"
                      f"{' (whole range)' if m['beyond_range'] else '  then: ' + m['failure']}")


def main():
    if len(sys.argv) != 2:
        print("usage: robustness_figure.py DIR (with DIR/robustness.json)", file=sys.stderr)
        return 2
    out = sys.argv[1]
    with open(os.path.join(out, "robustness.json")) as f:
        doc = json.load(f)
    tables(doc)
    for p in (push_figure(doc, out), model_figure(doc, out)):
        if p:
            print(f"wrote {p}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
