#!/usr/bin/python3
"""pivot push / pause / resume on a lockstep walk (domain 156), through pivot_simctl as a user
runs it, and pause / resume again through pivot tap pub (a sample typed in as YAML/JSON): the push shows in the post-impact states and the walk recovers from it; a pause stops
the walk and a resume continues it; a push beyond the plant's limit is refused with exit 4."""
import csv
import json
import os
import queue
import subprocess
import sys
import tempfile
import threading
import time

BIN = sys.argv[1]
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
D = 156
W = tempfile.mkdtemp(prefix="pivot-live-")
env = dict(os.environ, PIVOT_DOMAIN=str(D), CYCLONEDDS_URI="file://" + os.path.join(ROOT, "deploy", "dds", "loopback.xml"))
PUSH = ["push", "--force", "0,120,0", "--duration", "0.1"]  # 12 N s sideways on the torso


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def simctl(*words):
    r = subprocess.run([os.path.join(BIN, "pivot_simctl"), "--domain", str(D), *words], env=env, capture_output=True, text=True,
                       timeout=30)
    print(f"pivot simctl {' '.join(words)}: exit {r.returncode}: {(r.stdout + r.stderr).strip()}")
    return r.returncode


def tap_pub(topic, text):
    r = subprocess.run([os.path.join(BIN, "pivot_tap"), "pub", topic, text, "--domain", str(D)], env=env, capture_output=True,
                       text=True, timeout=30)
    print(f"pivot tap pub {topic} {text!r}: exit {r.returncode}: {(r.stdout + r.stderr).strip()}")
    return r.returncode


sup = subprocess.Popen([sys.executable, os.path.join(ROOT, "deploy", "tools", "pivot_up.py"), "--clock", "lockstep", "--domain", str(D),
                        # the paper's pin: its post-impact state is a clean section of the orbit (1e-3 below); on
                        # frictional ground the touchdown sample is mid-impact (docs/robot.md)
                        "--contact", "pinned",
                        "--log-dir", os.path.join(W, "logs"), "--quiet"], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
mon = subprocess.Popen([os.path.join(BIN, "pivot_monitor"), "--domain", str(D), "--seconds", "40", "--out", os.path.join(W, "run")],
                       env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
lines = queue.Queue()
threading.Thread(target=lambda: [lines.put((time.monotonic(), l)) for l in mon.stdout], daemon=True).start()


def next_step(timeout):
    """The next step the monitor reports (its per-step line), or None within timeout seconds."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        try:
            _, l = lines.get(timeout=max(0.01, end - time.monotonic()))
        except queue.Empty:
            return None
        f = l.split()
        if len(f) > 3 and f[0] == "pivot" and f[1] == "walk:" and f[2].isdigit():
            return int(f[2])
    return None


try:
    step = 0
    while step < 10:
        s = next_step(60)
        if s is None:
            fail("the lockstep walk did not reach step 10")
        step = s
    if simctl(*PUSH) != 0:
        fail("the push was not carried out")
    push_step = step
    if simctl("push", "--force", "0,100000,0", "--duration", "0.1") != 4:
        fail("a push of 100 kN was not refused by the plant")
    if simctl("push", "--force", "5000,0,0", "--duration", "10") != 4:  # 50,000 N s: force and duration each in range
        fail("a push of 50,000 N s was not refused by the plant (impulse limit)")
    if simctl("push", "--force", "0,1,0") != 2:
        fail("a push without --duration was not refused on the command line")
    while step < 40:
        s = next_step(60)
        if s is None:
            fail("the walk stopped after the push")
        step = s
    if simctl("pause") != 0:
        fail("pause was not carried out")
    while next_step(0.3) is not None:  # lines already on their way
        pass
    if next_step(1.5) is not None:
        fail("the walk went on while paused")
    print("paused: no step in 1.5 s")
    if simctl("resume") != 0:
        fail("resume was not carried out")
    if next_step(10) is None:
        fail("the walk did not continue after resume")
    print("resumed: walking again")
    # The same through pivot tap pub: a sample typed in, its type and QoS from discovery.
    if tap_pub("SimControl", "{command: SIM_PAUSE}") != 0:
        fail("tap pub of a pause was not carried out")
    while next_step(0.3) is not None:
        pass
    if next_step(1.5) is not None:
        fail("the walk went on after tap pub SimControl '{command: SIM_PAUSE}'")
    print("paused by tap pub: no step in 1.5 s")
    if tap_pub("SimControl", "{command: SIM_JUMP}") != 3:
        fail("tap pub of an unknown enumerator was not refused with exit 3")
    if tap_pub("SimControl", '{"command": "SIM_RESUME"}') != 0:
        fail("tap pub of a resume was not carried out")
    if next_step(10) is None:
        fail("the walk did not continue after tap pub resume")
    print("resumed by tap pub: walking again")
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
post = {int(r["step"]): (float(r["xc"]), abs(float(r["yc"])), abs(float(r["lx"])), float(r["ly"])) for r in rows}
# The orbit: period 1, or 2 when the left and right steps differ (as Walking.* accept): each
# step against the mean of its parity's steps among the last 10.
fixed_of = {}
for parity in (0, 1):
    last = [post[k] for k in sorted(post) if k % 2 == parity][-5:]
    fixed_of[parity] = [sum(v[i] for v in last) / len(last) for i in range(4)]
fixed = [(fixed_of[0][i] + fixed_of[1][i]) / 2 for i in range(4)]
dev = {k: max(abs(v[i] - fixed_of[k % 2][i]) for i in range(4)) for k, v in post.items()}
print(f"orbit: left and right steps differ by {max(abs(fixed_of[0][i] - fixed_of[1][i]) for i in range(4)):.2e} (period 2 above 1e-6)")
seen = max(dev.get(k, 0) for k in range(push_step + 1, push_step + 4))
# Back on the orbit: the first step from which every later one is within 1e-3 of it. Mostly 5-10
# steps after the push; a push that lands where the post-impact torque saturation lasts 20 ticks
# instead of 16 (the QP runs every 5 ticks) leaves the walk near a second, slowly repelling fixed
# point of the step map (period 0.477 s, |y_c+| 0.1335 m) for up to 22 steps: reproduced by
# `pivot sim --contact pinned --push 10,0.9,90,12` (back 23 steps after the push; over 100 phases 0.00-0.99 the rest are back within 17). docs/results.md "Recovery time after a push".
RETURN_STEPS = 28
late_dev = [k for k in sorted(dev) if k > push_step and dev[k] > 1e-3]
back = (late_dev[-1] + 1) if late_dev else push_step + 1
after = max(dev[k] for k in dev if k >= push_step + RETURN_STEPS)
print(f"push at step {push_step}: largest post-impact deviation in the next 3 steps {seen:.4f}; "
      f"within 1e-3 of the orbit from step {back} on ({back - push_step} steps after the push); from step "
      f"{push_step + RETURN_STEPS} on {after:.2e} (fixed point x_c {fixed[0]:.4f} |y_c| {fixed[1]:.4f} L_y/m {fixed[3]:.4f})")
if seen < 5e-3:
    fail("the push did not show in the post-impact states")
if after > 1e-3:
    fail(f"the walk did not return to its orbit within {RETURN_STEPS} steps of the push")
print(f"live commands test passed ({summary['steps']} steps)")
