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
  pivot fault STAGE starve [--for S] [--share F]
                                         for S seconds the process runs only a share F (default
                                         0.1) of the time, in 10 ms periods (SIGSTOP/SIGCONT: it
                                         works on SCHED_FIFO processes too): a process starved of
                                         CPU, which answers late
  pivot fault STAGE partition [--for S]  cut the stage's host off the network for S seconds (its
                                         link down), then join it again; needs a stack started
                                         with pivot up --standby-host (each lane on its own host)
  pivot fault coreN stall [--for S] [--times K] [--every P]
                                         take core N away: a SCHED_FIFO 99 thread pinned to it
                                         spins S seconds (default 0.05, at most 0.2), K times
                                         (default 1), one every P seconds (default 1); every
                                         process on that core stalls, as when a hypervisor
                                         deschedules the vCPU (needs SCHED_FIFO: root)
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
import json
import glob
import os
import re
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import netns_hosts  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MAX_STOP_S = 60.0
MAX_STALL_S = 0.2
MAX_STALLS = 100
STARVE_PERIOD_S = 0.01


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


def partition(a, log_dir):
    hosts_file = os.path.join(log_dir, "hosts.json")
    if not os.path.isfile(hosts_file):
        raise FaultError("partition needs a stack on several hosts (pivot up --standby-host): no hosts.json in " + log_dir)
    with open(hosts_file) as f:
        hosts = json.load(f)["hosts"]
    host = "robot" if a.stage == "plant" else "b" if a.stage.endswith("-b") else "a"
    h = hosts.get(host)
    if not h:
        raise FaultError(f"no host {host!r} in {hosts_file}")
    if host == "robot":
        print("pivot fault: WARNING: partitioning the robot host cuts the plant off from both lanes", file=sys.stderr)

    def link(state):
        cmd = netns_hosts.partition_command(hosts, host, state)
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            raise FaultError(f"{' '.join(cmd)}: {r.stderr.strip()}")
    link("down")
    print(f"{stamp()} partitioned host {host} ({h['netns']}, {a.stage}'s) for {a.seconds:g} s", flush=True)
    try:
        time.sleep(a.seconds)
    finally:
        link("up")
        print(f"{stamp()} host {host} joined again", flush=True)
    return 0


def stall(a):
    """coreN stall: a SCHED_FIFO 99 spinner pinned to core N, a.times times."""
    m = re.fullmatch(r"core(\d+)", a.stage)
    if not m:
        raise FaultError(f"stall takes a core (core0, core1, ...), not {a.stage!r}")
    core, secs = int(m.group(1)), 0.05 if a.seconds is None else a.seconds
    if core not in os.sched_getaffinity(0):
        raise FaultError(f"no core {core} here (cores {sorted(os.sched_getaffinity(0))})")
    if not (0 < secs <= MAX_STALL_S):
        raise FaultError(f"--for must be in (0, {MAX_STALL_S:g}] s for a stall")
    if not (1 <= a.times <= MAX_STALLS) or not (secs < a.every <= 60):
        raise FaultError(f"--times must be 1..{MAX_STALLS}, --every longer than --for and at most 60 s")
    a.started = time.time()
    pid = os.fork()
    if pid == 0:  # the spinner
        code = 0
        try:
            os.sched_setaffinity(0, {core})
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(99))
            t0 = time.monotonic()
            for k in range(a.times):
                while time.monotonic() < t0 + k * a.every:
                    time.sleep(0.001)
                t, began = time.monotonic(), stamp()
                while time.monotonic() - t < secs:
                    pass
                print(f"{began} core {core} stalled until {stamp()} ({k + 1} of {a.times})", flush=True)  # each window, for the judges
        except PermissionError:
            code = 5
        os._exit(code)
    print(f"{stamp()} stalling core {core}: {a.times} x {secs * 1e3:g} ms, one every {a.every:g} s (SCHED_FIFO 99)", flush=True)
    _, status = os.waitpid(pid, 0)
    if os.waitstatus_to_exitcode(status) == 5:
        raise FaultError("SCHED_FIFO is not permitted here (needs root or CAP_SYS_NICE)")
    print(f"{stamp()} core {core} free again", flush=True)
    return 0


def stamp():
    t = time.time()
    return time.strftime("%H:%M:%S", time.gmtime(t)) + f".{int(t * 1000) % 1000:03d}"  # UTC, as the services' logs


def main(argv=None):
    ap = argparse.ArgumentParser(prog="pivot fault", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("stage")
    ap.add_argument("fault", choices=["kill", "stop", "garbage", "mute", "starve", "stall", "partition"])
    ap.add_argument("--for", dest="seconds", type=float, default=None,
                    help="how long the fault lasts [s] (default 1; stall: 0.05)")
    ap.add_argument("--share", type=float, default=0.1, help="starve: the share of the time the process still runs")
    ap.add_argument("--times", type=int, default=1, help="stall: how many stalls")
    ap.add_argument("--every", type=float, default=1.0, help="stall: one stall every P seconds")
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
        if a.fault == "stall":
            return stall(a)
        a.seconds = 1.0 if a.seconds is None else a.seconds
        if not (0 < a.seconds <= MAX_STOP_S):
            raise FaultError(f"--for must be in (0, {MAX_STOP_S:g}] s")
        if not (0 < a.share < 1):
            raise FaultError("--share must be in (0, 1)")
        path = find_status(a.logs)
        pids, state = read_status(path)
        if state != "running":
            raise FaultError(f"{path}: the stack is {state or 'not running'}")
        if a.stage not in pids:
            raise FaultError(f"no stage {a.stage!r} in {path} (stages: {', '.join(pids)})")
        pid = pids[a.stage]
        a.started = time.time()
        if a.fault == "partition":
            return partition(a, os.path.dirname(path))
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
        if a.fault == "starve":
            print(f"{stamp()} starved {a.stage} (pid {pid}) for {a.seconds:g} s (runs {a.share:.0%} of the time)", flush=True)
            end = time.monotonic() + a.seconds
            try:
                while time.monotonic() < end:
                    os.kill(pid, signal.SIGSTOP)
                    time.sleep((1 - a.share) * STARVE_PERIOD_S)
                    os.kill(pid, signal.SIGCONT)
                    time.sleep(a.share * STARVE_PERIOD_S)
            finally:
                try:
                    os.kill(pid, signal.SIGCONT)
                    print(f"{stamp()} {a.stage} (pid {pid}) runs freely again", flush=True)
                except ProcessLookupError:
                    print(f"{stamp()} {a.stage} (pid {pid}) is gone (killed as hung by the supervisor)", flush=True)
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
