#!/usr/bin/python3
"""Every C++ program takes its command line one way (CLI11, common/cli): --help exits 0 and
prints the options; a bad value, an unknown flag or a missing value exits 2 with a line naming
the flag, before any DDS or simulation work. And no program parses argv by hand (atoi, atof,
argv[i]) in services/ or tools/. Usage: check_command_lines.py BIN_DIR"""
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# program: one bad value (flag, value) the program must refuse, and words it needs besides.
PROGRAMS = {
    "pivot_plant": (["--domain", "5x"], []),
    "pivot_estimator": (["--max-seconds", "nan"], []),
    "pivot_planner": (["--domain", "233"], []),
    "pivot_mpc": (["--max-seconds", "-1"], []),
    "pivot_chain": (["--domain", "1.5"], []),
    "pivot_monitor": (["--seconds", "inf"], []),
    "pivot_bridge": (["--port", "8765x"], []),
    "pivot_mujoco_plant": (["--cpu", "1x"], ["--model", "none.xml"]),
    "pivot_status_watch": (["--domain", "-1"], []),
    "pivot_mjcf": (["--bogus", "1"], []),
    "pivot_simctl": (["--wait", "0"], ["pause"]),
    "pivot_gaitctl": (["--domain", "x"], []),
    "pivot_estop": (["--wait", "61"], []),
    "pivot_sim": (["--steps", "3x"], []),
    "pivot_poincare": (["--delta", "0"], []),
    "pivot_robustness": (["--phases", "0,1.5"], []),
    "pivot_bench": (["--steps", "0"], []),
    "pivot_table": (["--last", "-2"], ["a.mcap", "b.csv"]),
    "pivot_ddsping": (["--count", "1e3x"], ["ping"]),
    "pivot_jitter": (["--cores", "0"], []),
    "pivot_tap": (["--seconds", "nan"], ["hz", "SensorState"]),
}


def run(path, words):
    env = dict(os.environ, CYCLONEDDS_URI="file://" + os.path.join(ROOT, "deploy/dds/loopback.xml"), PIVOT_INSECURE="1")
    return subprocess.run([path] + words, capture_output=True, text=True, timeout=20, env=env)


def main():
    bin_dir = sys.argv[1]
    problems = []
    for program, (bad, needed) in PROGRAMS.items():
        path = os.path.join(bin_dir, program)
        if not os.path.exists(path):
            problems.append(f"{program}: not built in {bin_dir}")
            continue
        help_words = ["hz", "--help"] if program == "pivot_tap" else ["--help"]
        h = run(path, help_words)
        if h.returncode != 0 or "Options:" not in h.stdout:
            problems.append(f"{program} --help: exit {h.returncode}, want 0 and the options on stdout")
        r = run(path, needed + bad)
        if r.returncode != 2 or bad[0] not in r.stderr:
            problems.append(f"{program} {' '.join(needed + bad)}: exit {r.returncode}, want 2 and a line naming {bad[0]}; "
                            f"stderr: {r.stderr.strip()[:200]!r}")
        u = run(path, needed + ["--no-such-flag"])
        if u.returncode != 2:
            problems.append(f"{program} --no-such-flag: exit {u.returncode}, want 2")
    hand = re.compile(r"\bato[if]\s*\(|\bargv\s*\[")
    for top in ("services", "tools"):
        for d, dirs, files in os.walk(os.path.join(ROOT, top)):
            dirs[:] = [x for x in dirs if x != "node_modules"]
            for f in files:
                if not f.endswith((".cpp", ".hpp", ".h")):
                    continue
                p = os.path.join(d, f)
                for n, line in enumerate(open(p, errors="replace"), 1):
                    if hand.search(line):
                        problems.append(f"{os.path.relpath(p, ROOT)}:{n}: hand-rolled argument parsing: {line.strip()}")
    for p in problems:
        print(p)
    print(f"{len(PROGRAMS)} programs checked, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
