#!/usr/bin/python3
"""pivot up: the supervisor. Starts the services of a launch file in order, waits until each
reports ready, restarts services that die (policy and backoff from the launch file), writes one
log file per service, prints a live status line, and on Ctrl-C / SIGTERM stops everything."""
import argparse
import ctypes
import os
import signal
import subprocess
import sys
import time

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PR_SET_PDEATHSIG = 1
STATUS_LINE_PERIOD_S = 5.0  # when stdout is not a terminal


class LaunchError(Exception):
    pass


def load_launch(path, clock, plant, standby=False):
    try:
        with open(path) as f:
            doc = yaml.safe_load(f)
    except OSError as e:
        raise LaunchError(f"{path}: cannot read: {e.strerror}")
    except yaml.YAMLError as e:
        raise LaunchError(f"{path}: YAML error: {e}")
    if not isinstance(doc, dict) or not isinstance(doc.get("services"), list) or not doc["services"]:
        raise LaunchError(f"{path}: needs a non-empty 'services' list")
    unknown = set(doc) - {"restart", "ready_timeout_s", "services"}
    if unknown:
        raise LaunchError(f"{path}: unknown keys {sorted(unknown)}")
    restart = doc.get("restart", {}) or {}
    policy = restart.get("policy", "on-failure")
    if policy not in ("always", "on-failure", "never"):
        raise LaunchError(f"{path}: restart.policy must be always, on-failure or never, got {policy!r}")
    services = []
    for i, s in enumerate(doc["services"]):
        if not isinstance(s, dict) or "name" not in s or "command" not in s:
            raise LaunchError(f"{path}: services[{i}] needs 'name' and 'command'")
        bad = set(s) - {"name", "command", "ready", "role"}
        if bad:
            raise LaunchError(f"{path}: services[{i}] ({s['name']}): unknown keys {sorted(bad)}")
        if not isinstance(s["command"], list) or not s["command"]:
            raise LaunchError(f"{path}: services[{i}] ({s['name']}): 'command' must be a non-empty list")
        if s.get("role") not in (None, "plant", "standby"):
            raise LaunchError(f"{path}: services[{i}] ({s['name']}): role must be plant or standby, got {s.get('role')!r}")
        if plant == "none" and s.get("role") == "plant":
            continue
        if s.get("role") == "standby" and not standby:
            continue
        engine = plant if plant in ("ode", "model") else "ode"
        cmd = [str(c).replace("${clock}", clock).replace("${engine}", engine) for c in s["command"]]
        exe = os.path.join(os.environ.get("PIVOT_BUILD_DIR", os.path.join(ROOT, "build")), "bin", cmd[0])
        if not os.path.exists(exe):
            raise LaunchError(f"{path}: services[{i}] ({s['name']}): {exe} not found (deploy/pivot build)")
        cmd[0] = exe
        services.append({"name": s["name"], "cmd": cmd, "ready": s.get("ready"), "role": s.get("role")})
    return {
        "policy": policy,
        "max_restarts": int(restart.get("max_restarts", 5)),
        "backoff": float(restart.get("backoff_s", 0.5)),
        "backoff_max": float(restart.get("backoff_max_s", 8.0)),
        "ready_timeout": float(doc.get("ready_timeout_s", 15)),
        "services": services,
    }


def die_with_parent():
    ctypes.CDLL("libc.so.6").prctl(PR_SET_PDEATHSIG, signal.SIGTERM)


class Service:
    def __init__(self, spec, log_dir, env):
        self.spec, self.env = spec, env
        self.log_path = os.path.join(log_dir, spec["name"] + ".log")
        self.proc, self.restarts, self.started, self.next_start = None, 0, 0.0, None

    def start(self):
        log = open(self.log_path, "a")
        log.write(f"--- start {' '.join(self.spec['cmd'])}\n")
        log.flush()
        self.proc = subprocess.Popen(self.spec["cmd"], stdout=log, stderr=subprocess.STDOUT, env=self.env,
                                     preexec_fn=die_with_parent, cwd=ROOT)
        self.started = time.time()
        log.close()

    def ready(self, timeout):
        if not self.spec["ready"]:
            return True
        end = time.time() + timeout
        while time.time() < end:
            if self.proc.poll() is not None:
                return False
            with open(self.log_path) as f:
                text = f.read().split("--- start")[-1]
            if self.spec["ready"] in text:
                return True
            time.sleep(0.05)
        return False

    def stop(self, grace=3.0):
        if self.proc and self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(grace)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--launch", default=os.path.join(ROOT, "deploy", "launch", "stack.yaml"))
    ap.add_argument("--plant", default="ode", choices=["ode", "model", "none"],
                    help="ode: the ODE plant; model: the paper's hybrid model (RK4 + impact map); none: an external plant")
    ap.add_argument("--clock", default="realtime", choices=["realtime", "lockstep"])
    ap.add_argument("--domain", type=int, default=None)
    ap.add_argument("--log-dir", default=None)
    ap.add_argument("--seconds", type=float, default=0, help="stop after this long (0: until Ctrl-C)")
    ap.add_argument("--quiet", action="store_true", help="no live status line")
    ap.add_argument("--standby", action="store_true",
                    help="also start the services with role: standby (a hot-standby MPC beside the primary)")
    a = ap.parse_args()
    try:
        launch = load_launch(a.launch, a.clock, a.plant, a.standby)
    except LaunchError as e:
        print(f"pivot up: {e}", file=sys.stderr)
        return 3
    log_dir = a.log_dir or os.path.join(ROOT, "run", time.strftime("up-%Y%m%d-%H%M%S"), "logs")
    os.makedirs(log_dir, exist_ok=True)
    env = dict(os.environ)
    env.setdefault("CYCLONEDDS_URI", "file://" + os.path.join(ROOT, "deploy", "dds", "loopback.xml"))
    if a.domain is not None:
        env["PIVOT_DOMAIN"] = str(a.domain)
    services = [Service(s, log_dir, env) for s in launch["services"]]
    stopping = []

    def on_signal(sig, _):
        stopping.append(sig)

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    status_file = os.path.join(log_dir, "supervisor.status")

    def write_status(state):
        with open(status_file, "w") as f:
            f.write(f"state {state}\nrestarts {sum(s.restarts for s in services)}\n")
            for s in services:
                f.write(f"{s.spec['name']} pid {s.proc.pid if s.proc else 0} restarts {s.restarts}\n")

    def shutdown(code):
        for s in reversed(services):
            s.stop()
        write_status("stopped")
        print(f"\npivot up: stopped ({sum(s.restarts for s in services)} restarts); logs in {log_dir}", flush=True)
        return code

    print(f"pivot up: logs in {log_dir}", flush=True)
    for s in services:
        s.start()
        if not s.ready(launch["ready_timeout"]):
            print(f"pivot up: {s.spec['name']} did not become ready (see {s.log_path}):", file=sys.stderr)
            with open(s.log_path) as f:
                print("".join(f.readlines()[-10:]), file=sys.stderr)
            return shutdown(1)
        print(f"pivot up: {s.spec['name']} ready (pid {s.proc.pid})", flush=True)
        if stopping:
            return shutdown(0)
    if a.plant == "none":
        print("pivot up: --plant none: waiting for an external plant (a hardware driver) to publish SensorState", flush=True)
    write_status("running")
    t0 = time.time()
    interactive, last_line = sys.stdout.isatty(), 0.0
    while not stopping:
        if a.seconds and time.time() - t0 > a.seconds:
            break
        for s in services:
            rc = s.proc.poll()
            if rc is None or s.next_start is not None:
                if s.next_start is not None and time.time() >= s.next_start:
                    s.next_start = None
                    s.start()
                    print(f"\npivot up: restarted {s.spec['name']} (restart {s.restarts}, pid {s.proc.pid})", flush=True)
                    write_status("running")
                continue
            restart = launch["policy"] == "always" or (launch["policy"] == "on-failure" and rc != 0)
            print(f"\npivot up: {s.spec['name']} exited with status {rc}", flush=True)
            if not restart:
                continue
            if s.restarts >= launch["max_restarts"]:
                print(f"pivot up: {s.spec['name']} died {s.restarts + 1} times; giving up", file=sys.stderr)
                return shutdown(1)
            delay = min(launch["backoff"] * (2 ** s.restarts), launch["backoff_max"])
            s.restarts += 1
            s.next_start = time.time() + delay
        if not a.quiet:
            line = "  ".join(f"{s.spec['name']}:{'up' if s.proc.poll() is None else 'down'}({s.restarts})" for s in services)
            if interactive:  # one status line rewritten in place
                print(f"\rpivot up: {time.time() - t0:7.1f} s  {line}   ", end="", flush=True)
            elif time.time() - last_line >= STATUS_LINE_PERIOD_S:  # a log file: a whole line now and then
                print(f"pivot up: {time.time() - t0:7.1f} s  {line}", flush=True)
                last_line = time.time()
        time.sleep(0.2)
    return shutdown(0)


if __name__ == "__main__":
    sys.exit(main())
