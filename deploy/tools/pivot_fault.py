#!/usr/bin/python3
"""pivot fault: inject one fault into a stage of a running stack (pivot up / pivot walk), as a
test harness does and as a user can by hand.

  pivot fault STAGE kill                 SIGKILL the stage's process (the supervisor restarts it)
  pivot fault STAGE stop [--for S]       SIGSTOP it for S seconds (default 1), then SIGCONT: a hung
                                         process, or a host that stops answering
  pivot fault STAGE garbage [--for S]    for S seconds the stage answers garbage (a NaN estimate or
                                         reference, a torque 40 x the limit)
  pivot fault STAGE mute [--for S]       for S seconds the stage answers nothing but keeps its
                                         ServiceStatus heartbeat
  (garbage and mute need the stack started with pivot up|walk --fault-injection: SIGUSR1 and
  SIGUSR2 toggle the stage's fault switch, common/dds/include/pivot/dds/fault_switch.hpp)

  --wait-repaired S                      then wait (at most S seconds) until the plant has a ready
                                         standby again (its log: "redundancy restored"), and say
                                         how long the repair took: the moment a next fault is
                                         again a single fault

STAGE is a service name of the supervisor (estimator, planner, mpc, chain, plant, and with
--standby estimator-b, planner-b, mpc-b, chain-b). The process is found in the supervisor's
status file (<log dir>/supervisor.status): --logs DIR names the log folder, else the newest
running one under run/. One line per action, with wall-clock times, goes to stdout."""
import argparse
import calendar
import glob
import os
import re
import signal
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MAX_STOP_S = 60.0


class FaultError(Exception):
    pass


def read_status(path):
    """{service: pid} of a supervisor.status file, and its state."""
    pids, state = {}, None
    with open(path) as f:
        for line in f:
            parts = line.split()
            if len(parts) >= 2 and parts[0] == "state":
                state = parts[1]
            elif len(parts) >= 3 and parts[1] == "pid":
                try:
                    pids[parts[0]] = int(parts[2])
                except ValueError:
                    raise FaultError(f"{path}: bad pid in line {line.strip()!r}")
    return pids, state


def find_status(logs):
    if logs:
        path = logs if os.path.basename(logs) == "supervisor.status" else os.path.join(logs, "supervisor.status")
        if not os.path.isfile(path):
            path = os.path.join(logs, "logs", "supervisor.status")  # a run folder of pivot walk
        if not os.path.isfile(path):
            raise FaultError(f"no supervisor.status in {logs}")
        return path
    candidates = sorted(glob.glob(os.path.join(ROOT, "run", "**", "supervisor.status"), recursive=True), key=os.path.getmtime,
                        reverse=True)
    for path in candidates:
        if read_status(path)[1] == "running":
            return path
    raise FaultError("no running stack found under run/ (pivot up or pivot walk); name its log folder with --logs DIR")


LOG_STAMP = re.compile(r"^(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d)(\.\d+)?Z ")


def redundancy_events(plant_log):
    """[(wall time, 'lost' | 'restored')] of the plant's log, in order."""
    events = []
    try:
        with open(plant_log, errors="replace") as f:
            for line in f:
                kind = "lost" if "no standby ready to take over" in line else "restored" if "redundancy restored" in line else None
                m = LOG_STAMP.match(line) if kind else None
                if m:
                    t = calendar.timegm(time.strptime(m.group(1), "%Y-%m-%dT%H:%M:%S")) + float(m.group(2) or 0)
                    events.append((t, kind))
    except FileNotFoundError:
        pass
    return events


def wait_repaired(plant_log, since, limit_s, settle_s=1.0):
    """Seconds from `since` until the plant had a ready standby again (0 if the fault never
    cost it one); raises FaultError after limit_s."""
    time.sleep(settle_s)  # a loss shows in the plant's log within the command timeout
    deadline = time.time() + limit_s
    while True:
        after = [e for e in redundancy_events(plant_log) if e[0] >= since - 0.05]
        lost = [e for e in after if e[1] == "lost"]
        if not lost:
            return 0.0
        if after[-1][1] == "restored":
            return after[-1][0] - since
        if time.time() > deadline:
            raise FaultError(f"no standby ready again {time.time() - since:.1f} s after the fault (see {plant_log})")
        time.sleep(0.1)


def stamp():
    t = time.time()
    return time.strftime("%H:%M:%S", time.localtime(t)) + f".{int(t * 1000) % 1000:03d}"


def main(argv=None):
    ap = argparse.ArgumentParser(prog="pivot fault", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("stage")
    ap.add_argument("fault", choices=["kill", "stop", "garbage", "mute"])
    ap.add_argument("--for", dest="seconds", type=float, default=1.0, help="stop: how long the process stays stopped [s]")
    ap.add_argument("--logs", default=None, help="the stack's log folder (or pivot walk's run folder)")
    ap.add_argument("--wait-repaired", type=float, default=None, metavar="S",
                    help="then wait at most S s until the plant has a ready standby again")
    a = ap.parse_args(argv)
    try:
        code = inject(a)
        if code == 0 and a.wait_repaired is not None:
            took = wait_repaired(os.path.join(os.path.dirname(find_status(a.logs)), "plant.log"), a.started, a.wait_repaired)
            print(f"{stamp()} repaired: a standby ready again {took:.2f} s after the fault" if took else
                  f"{stamp()} no standby was lost", flush=True)
        return code
    except FaultError as e:
        print(f"pivot fault: {e}", file=sys.stderr)
        return 3


def inject(a):
    try:
        if not (0 < a.seconds <= MAX_STOP_S):
            raise FaultError(f"--for must be in (0, {MAX_STOP_S:g}] s")
        path = find_status(a.logs)
        pids, state = read_status(path)
        if state != "running":
            raise FaultError(f"{path}: the stack is {state or 'not running'}")
        if a.stage not in pids:
            raise FaultError(f"no stage {a.stage!r} in {path} (stages: {', '.join(pids)})")
        pid = pids[a.stage]
        a.started = time.time()
        if a.fault == "kill":
            os.kill(pid, signal.SIGKILL)
            print(f"{stamp()} killed {a.stage} (pid {pid})", flush=True)
            return 0
        if a.fault in ("garbage", "mute"):
            toggle = signal.SIGUSR1 if a.fault == "garbage" else signal.SIGUSR2
            os.kill(pid, toggle)
            print(f"{stamp()} {a.fault} {a.stage} (pid {pid}) for {a.seconds:g} s", flush=True)
            time.sleep(a.seconds)
            try:
                os.kill(pid, toggle)
                print(f"{stamp()} {a.stage} (pid {pid}) answering normally again", flush=True)
            except ProcessLookupError:
                print(f"{stamp()} {a.stage} (pid {pid}) is gone (restarted by the supervisor)", flush=True)
            return 0
        os.kill(pid, signal.SIGSTOP)
        print(f"{stamp()} stopped {a.stage} (pid {pid}) for {a.seconds:g} s", flush=True)
        try:
            time.sleep(a.seconds)
        finally:
            try:
                os.kill(pid, signal.SIGCONT)
                print(f"{stamp()} continued {a.stage} (pid {pid})", flush=True)
            except ProcessLookupError:  # the supervisor killed it as hung meanwhile
                print(f"{stamp()} {a.stage} (pid {pid}) is gone (killed as hung by the supervisor)", flush=True)
        return 0
    except ProcessLookupError:
        print(f"pivot fault: {a.stage}: the process is gone (restarting?)", file=sys.stderr)
        return 1
    except (FaultError, OSError) as e:
        print(f"pivot fault: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
