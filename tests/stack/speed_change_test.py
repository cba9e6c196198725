#!/usr/bin/python3
"""pivot gait --speed on a lockstep walk (domain 157), through pivot_gaitctl as a user runs it:
the walk leaves its orbit for a faster one and converges onto it within CONVERGE_STEPS steps
(post-impact state within 1e-3 of the new orbit's from then on); a speed out of reach is refused
on the command line (exit 2). PIVOT_LIVE_OUT=DIR keeps the run (steps.csv) for pivot plot."""
import csv
import json
import os
import queue
import shutil
import subprocess
import sys
import tempfile
import threading
import time

BIN = sys.argv[1]
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
D = 157
SPEED = 1.0            # m/s (LIP speed); the default gait's is 0.84
CHANGE_AT = 10         # step
CONVERGE_STEPS = 15    # stated bound: on the new orbit this many steps after the change
W = tempfile.mkdtemp(prefix="pivot-speed-")
env = dict(os.environ, PIVOT_DOMAIN=str(D), CYCLONEDDS_URI="file://" + os.path.join(ROOT, "deploy", "dds", "loopback.xml"))


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def gait(*words):
    r = subprocess.run([os.path.join(BIN, "pivot_gaitctl"), "--domain", str(D), *words], env=env, capture_output=True, text=True,
                       timeout=30)
    print(f"pivot gait {' '.join(words)}: exit {r.returncode}:\n  " + (r.stdout + r.stderr).strip().replace("\n", "\n  "))
    return r.returncode


sup = subprocess.Popen([sys.executable, os.path.join(ROOT, "deploy", "tools", "pivot_up.py"), "--clock", "lockstep", "--domain", str(D),
                        # the paper's pin: its post-impact state is a clean section of the orbit (1e-3 below); on
                        # frictional ground the touchdown sample is mid-impact (docs/robot.md)
                        "--contact", "pinned",
                        "--log-dir", os.path.join(W, "logs"), "--quiet"], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
mon = subprocess.Popen([os.path.join(BIN, "pivot_monitor"), "--domain", str(D), "--seconds", "30", "--out", os.path.join(W, "run")],
                       env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
lines = queue.Queue()
threading.Thread(target=lambda: [lines.put(l) for l in mon.stdout], daemon=True).start()


def next_step(timeout):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        try:
            l = lines.get(timeout=max(0.01, end - time.monotonic()))
        except queue.Empty:
            return None
        f = l.split()
        if len(f) > 3 and f[0] == "pivot" and f[1] == "walk:" and f[2].isdigit():
            return int(f[2])
    return None


try:
    step = 0
    while step < CHANGE_AT:
        s = next_step(60)
        if s is None:
            fail(f"the lockstep walk did not reach step {CHANGE_AT}")
        step = s
    if gait("--speed", "40") != 2:
        fail("a speed of 40 m/s was not refused")
    if gait("--speed", str(SPEED)) != 0:
        fail("the speed change was not taken into force")
    change_step = step
    mon.wait(timeout=120)
finally:
    if mon.poll() is None:
        mon.terminate()
    sup.terminate()
    sup.wait(30)

with open(os.path.join(W, "run", "summary.json")) as f:
    summary = json.load(f)
if summary["fallen"]:
    fail("the robot fell: " + str(summary.get("fall_reason")))
rows = list(csv.DictReader(open(os.path.join(W, "run", "steps.csv"))))
# Steps whose impact sample the monitor lost (a keep-last stream under load): their recorded
# post-impact state is a later tick's, not the orbit's, and they are left out (and printed).
late = set(summary.get("late_steps", []))
if late:
    print(f"left out: steps {sorted(late)}, whose impact sample the monitor lost ({summary.get('ground_truth_lost')} samples lost)")
rows = [r for r in rows if int(r["step"]) not in late and int(r["step"]) - 1 not in late]
steps = {int(r["step"]): r for r in rows}
post = {k: (float(r["xc"]), abs(float(r["yc"])), abs(float(r["lx"])), float(r["ly"])) for k, r in steps.items()}
# Forward speed per step: the pivot's advance along the walking direction (x) over the step's period.
speed = {k: (float(r["pivot_x"]) - float(steps[k - 1]["pivot_x"])) / float(r["period"])
         for k, r in steps.items() if k - 1 in steps and float(r["period"]) > 0}
ks = sorted(post)
if ks[-1] < change_step + CONVERGE_STEPS + 10:
    fail(f"only {ks[-1]} steps: too few after the change at {change_step}")
last = [post[k] for k in ks[-10:]]
orbit = [sum(v[i] for v in last) / len(last) for i in range(4)]
dev = {k: max(abs(post[k][i] - orbit[i]) for i in range(4)) for k in ks}
settled = next(k for k in ks if all(dev[j] <= 1e-3 for j in ks if j >= k))
pre = [speed[k] for k in range(change_step - 5, change_step) if k in speed]
before = sum(pre) / len(pre)
# The last ten steps with a speed (a left-out step takes its successor's speed with it).
tail = [k for k in ks if k in speed][-10:]
after = sum(speed[k] for k in tail) / len(tail)
print(f"speed per step: " + " ".join(f"{k}:{speed[k]:.3f}" for k in ks if k in speed))
print(f"speed change at step {change_step} to LIP speed {SPEED} m/s: measured {before:.3f} -> {after:.3f} m/s; "
      f"on the new orbit (post-impact within 1e-3) from step {settled}, {settled - change_step} steps after the change; "
      f"new orbit x_c+ {orbit[0]:.4f} |y_c+| {orbit[1]:.4f} L_y+/m {orbit[3]:.4f}")
if after - before < 0.08:
    fail("the walk did not speed up")
if settled - change_step > CONVERGE_STEPS:
    fail(f"not on the new orbit within {CONVERGE_STEPS} steps of the change")
keep = os.environ.get("PIVOT_LIVE_OUT")
if keep:
    shutil.copytree(os.path.join(W, "run"), keep, dirs_exist_ok=True)
    with open(os.path.join(keep, "speed_change.json"), "w") as f:
        json.dump({"change_step": change_step, "lip_speed_mps": SPEED, "settled_step": settled, "speed_before_mps": before,
                   "speed_after_mps": after, "converge_bound_steps": CONVERGE_STEPS}, f, indent=1)
    print(f"kept the run in {keep}")
print(f"speed change test passed ({summary['steps']} steps)")
