#!/usr/bin/python3
"""Where the lateral fixed point y_c+ of a walk comes from (docs/controller.md, "The lateral fixed
point"): pivot's capture law, or [PA eq. 34], checked link by link on the last complete step of a
run (pivot sim --out RUN_DIR: recording.csv, steps.csv) against the angular-momentum LIP.

  lateral_fixed_point.py [RUN_DIR] [--controller FILE] [--lip-only]

The capture law asks l_x+ - kappa y+ = -gamma (y_c^d - y+) of the next step. On a fixed point
with l_x+ = K y+ this gives y+ = gamma y_c^d / (gamma + kappa - K): y+ = y_c^d only if the orbit's
K equals the law's kappa = lambda z0 tanh(lambda T_n / 2). The LIP has K(T, z_dot) (impact map
[PA eq. 18] and the flow [PA eq. 26] over T), the robot its own; the script prints both, the
y+ each predicts, and the LIP's error over the step that makes the difference."""
import argparse
import csv
import math
import os
import sys

import numpy as np
import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MASS = 67.7


def lip_K(lam, z0, T, zdot):
    """l_x+ / y+ on the LIP's lateral fixed point: flow over T [PA eq. 26] then the impact map
    l_x+' = -l_x- + z_dot (y- + y+) [PA eq. 18] in the mirrored frame, y+' = y+ (the law's target met)."""
    c, s = math.cosh(lam * T), math.sinh(lam * T)
    return (lam * z0 * s + zdot * (1 + c)) / (1 + c + zdot * s / (lam * z0))


def lip_flow(lam, z0, y, l, T):
    """[PA eq. 26] with l_x = -z0 y_dot (docs/controller.md, Signs)."""
    c, s = math.cosh(lam * T), math.sinh(lam * T)
    return y * c - l / (lam * z0) * s, l * c - lam * z0 * y * s


def lip_step_map(law, gait, lam, z0, Tn, zdot, kappa):
    """The lateral step-to-step map of the LIP under a lateral law: (y+, l_x+) -> the next step's,
    with the step time T_n and z_dot- of the nominal gait (the sagittal plane on its orbit)."""
    yd, gamma = gait["yc_d"], gait.get("lateral_gain", 0.5)
    rho, lxd = gait.get("rho", 0.75), gait.get("Lx_d", 0.26)

    def F(x):
        ym, lm = lip_flow(lam, z0, x[0], x[1], Tn)
        if law == "capture":
            ys = (-lm + zdot * ym + gamma * yd) / (kappa - zdot + gamma)
        else:
            ys = yd + (1 if law == "paper" else -1) * rho * (lm ** 2 - lxd ** 2)
        return np.array([ys, -lm + zdot * (ym + ys)])  # [PA eq. 17] [PA eq. 18], mirrored frame
    return F


def lip_analysis(law, gait, lam, z0, Tn, zdot, kappa):
    F = lip_step_map(law, gait, lam, z0, Tn, zdot, kappa)
    x = np.array([gait["yc_d"], kappa * gait["yc_d"]])
    for _ in range(50):  # Newton on F(x) - x
        J = np.column_stack([(F(x + e) - F(x - e)) / 2e-7 for e in np.eye(2) * 1e-7])
        x = x - np.linalg.solve(J - np.eye(2), F(x) - x)
    J = np.column_stack([(F(x + e) - F(x - e)) / 2e-7 for e in np.eye(2) * 1e-7])
    return x, np.linalg.eigvals(J)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run", nargs="?", help="a pivot sim --out folder (not needed with --lip-only)")
    ap.add_argument("--controller", default=os.path.join(ROOT, "deploy", "config", "controller.yaml"))
    ap.add_argument("--lip-only", action="store_true", help="only the LIP's lateral step map under each law (no run needed)")
    a = ap.parse_args()
    gait = yaml.safe_load(open(a.controller))["gait"]
    g = 9.81
    z0, xs, lys, lym, yd = gait["z0"], gait["x_star"], gait["Ly_star"], gait["Ly_minus"], gait["yc_d"]
    gamma, law = gait.get("lateral_gain", 0.5), gait.get("lateral_law", "paper")
    lam = math.sqrt(g / z0)
    xL = math.sqrt((lym ** 2 - lys ** 2) / (g * z0) + xs ** 2)                            # [PA eq. 25]
    Tn = -math.log((xL * math.sqrt(g * z0) - lym) / (xs * math.sqrt(g * z0) - lys)) / lam  # [PA eq. 24]
    zdot_t = (lys - lym) / (xL - xs)                                                       # [PA eq. 23]
    kappa = lam * z0 * math.tanh(0.5 * lam * Tn)

    print("the LIP's lateral step-to-step map (T_n, the target z_dot-), fixed point and eigenvalues:")
    for law_name, r in (("capture", None), ("paper", 0.75), ("paper", 0.5), ("paper_as_printed", 0.75)):
        gg = dict(gait, rho=r) if r is not None else gait
        fp, ev = lip_analysis(law_name, gg, lam, z0, Tn, zdot_t, kappa)
        print(f"  {law_name:<17} {'rho ' + str(r) if r else '':<8} y+ {fp[0]:.4f} m  l_x+ {fp[1]:.4f}  eigenvalues "
              + ", ".join(f"{e.real:+.3f}" + (f"{e.imag:+.3f}i" if abs(e.imag) > 1e-9 else "") for e in ev)
              + f"  -> {'stable' if max(abs(ev)) < 1 else 'UNSTABLE'}")
    if a.lip_only or not a.run:
        return 0
    print()
    with open(os.path.join(a.run, "recording.csv")) as f:
        names = next(csv.reader(f))
    d = np.loadtxt(os.path.join(a.run, "recording.csv"), delimiter=",", skiprows=1)
    col = {n: d[:, i] for i, n in enumerate(names)}
    step = col["step"].astype(int)
    edges = np.flatnonzero(np.diff(step)) + 1
    a0, b0 = edges[-3], edges[-2]  # the last complete step [a0, b0), the next one starts at b0
    pre, post, nxt = b0 - 1, a0, b0
    T = col["t"][b0] - col["t"][a0]
    y_p, l_p = col["yc"][post], col["Lx"][post] / MASS
    y_m, l_m, zd_m = col["yc"][pre], col["Lx"][pre] / MASS, col["zc_dot"][pre]
    y_star = col["yc_star"][pre]
    y_n, l_n = col["yc"][nxt], col["Lx"][nxt] / MASS

    print(f"run {a.run}, lateral law '{law}', last complete step: T = {T:.4f} s (LIP nominal T_n = {Tn:.4f} s)")
    print(f"  post-impact  y+ = {y_p:.4f} m   l_x+ = {l_p:.4f} m^2/s   (next step: y+ = {y_n:.4f}, l_x+ = {l_n:.4f})")
    print(f"  pre-impact   y- = {y_m:.4f} m   l_x- = {l_m:.4f} m^2/s   z_dot- = {zd_m:.4f} m/s (target [PA eq. 23] {zdot_t:.4f})")
    print(f"\n1. the target is met at impact: y_c* at the last tick {y_star:.4f} m, next y+ {y_n:.4f} m "
          f"(error {1000 * (y_n - y_star):+.2f} mm)")
    l_map = -l_m + zd_m * (y_m + y_n)
    print(f"2. the impact map [PA eq. 18] l_x+ = -l_x- + z_dot- (y- + y+): {l_map:.4f} vs the robot's {l_n:.4f} "
          f"({100 * (l_map - l_n) / l_n:+.1f} %)")
    yf, lf = lip_flow(lam, z0, y_p, l_p, T)
    print(f"3. the LIP flow [PA eq. 26] from (y+, l_x+) over T: y- {yf:.4f} vs {y_m:.4f} ({1000 * (yf - y_m):+.2f} mm), "
          f"l_x- {lf:.4f} vs {l_m:.4f} ({100 * (lf - l_m) / abs(l_m):+.1f} %)")
    if law == "capture":
        K_n = lip_K(lam, z0, Tn, zdot_t)
        K_T = lip_K(lam, z0, T, zd_m)
        K_r = l_n / y_n
        pred = lambda K: gamma * yd / (gamma + kappa - K)
        print(f"\nfixed point of the capture law: y+ = gamma y_c^d / (gamma + kappa - K), kappa = {kappa:.4f} m/s, "
              f"gamma = {gamma}, y_c^d = {yd}")
        print(f"  {'K = l_x+/y+ of':<44} {'K [m/s]':>8} {'y+ [m]':>8}")
        print(f"  {'the LIP at T_n and the target z_dot-':<44} {K_n:8.4f} {pred(K_n):8.4f}   (docs' earlier prediction)")
        print(f"  {'the LIP at the robot T and z_dot-':<44} {K_T:8.4f} {pred(K_T):8.4f}")
        print(f"  {'the robot (next step l_x+ / y+)':<44} {K_r:8.4f} {pred(K_r):8.4f}   measured y+ {y_n:.4f}")
        law_y = (-l_m + zdot_t * y_m + gamma * yd) / (kappa - zdot_t + gamma)
        print(f"  the law itself at the robot's pre-impact (y-, l_x-): y+ = (-l_x- + z_dot_t y- + gamma y_c^d) / "
              f"(kappa - z_dot_t + gamma) = {law_y:.4f}   measured {y_n:.4f}")
        print(f"  sensitivity dy+/dK = y+ / (gamma + kappa - K) = {y_n / (gamma + kappa - K_r):.3f} s: "
              f"a {100 * (K_r - K_n) / K_n:+.1f} % larger K moves y+ by {1000 * (pred(K_r) - pred(K_n)):+.1f} mm")
    else:
        rho, lxd = gait["rho"], gait["Lx_d"]
        sign = 1 if law == "paper" else -1
        print(f"\nfixed point of [PA eq. 34] ({'sign-corrected' if sign > 0 else 'as printed'}): "
              f"y_c* = y_c^d {'+' if sign > 0 else '-'} rho (l_x-^2 - L_x^d^2) = {yd + sign * rho * (l_m ** 2 - lxd ** 2):.4f} m "
              f"with the robot's l_x- = {l_m:.4f}; measured y+ {y_n:.4f} m")
        print(f"  d y_c*/d l_x- = {2 * sign * rho * l_m:+.3f} s: the printed sign narrows the step as |l_x-| grows")
    return 0


if __name__ == "__main__":
    sys.exit(main())
