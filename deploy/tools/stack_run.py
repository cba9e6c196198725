#!/usr/bin/python3
"""The one stack harness: `pivot up` + `pivot_monitor` (+ the recorder) for one walk, into a run
folder. `deploy/pivot walk`, `pivot bench` (pivot_bench.run_stack, fault_bench) and the stack
tests (tests/stack/*.sh) all walk through it.

  stack_run.py --out DIR [--seconds S] [--clock realtime|lockstep] [--domain N]
               [--keys KEYSTORE] [--record] [--monitor-host robot] [--up-log FILE|-]
               [--monitor-log FILE|-] [--monitor-arg ARG ...] [-- PIVOT_UP_ARGS ...]

What it does, in order:
  1. `pivot up` (deploy/tools/pivot_up.py) with --log-dir DIR/logs --quiet and the arguments
     after `--`; its output goes to --up-log (default DIR/up.log; `-`: this terminal). Secured
     (`--secure --keys KEYSTORE`: --keys, else $PIVOT_KEYS, else run/keys, as pivot up), the
     monitor and the recorder as the identities `monitor` and `tap`; with $PIVOT_INSECURE=1
     all of it without DDS Security.
  2. Once the plant is ready ("plant ready" in pivot up's output, 40 s at most): the monitor
     for --seconds of simulated time into DIR (summary.json, steps.csv), told the supervisor's
     status file (DIR/logs/supervisor.status). --monitor-host robot: on the robot host of a
     multi-host stack (pivot up --standby-host writes DIR/logs/hosts.json), in its network
     namespace with its unicast DDS settings. --record: `pivot_tap record` of every stack topic
     into DIR/recording.mcap.
  3. Waits for whichever comes first: the monitor's end (the walk is done), the supervisor's
     (the stack failed: exit 1), or SIGINT/SIGTERM to this harness (a test's "stop now": the
     monitor is interrupted and still writes its summary).
  4. Stops the recorder, then the stack (SIGINT to pivot up, which stops its services in order;
     SIGTERM if it has not stopped within 30 s).
Exit status: the monitor's, 1 if the stack stopped first or never became ready.
"""
import argparse
import json
import os
import signal
import subprocess
import sys
import threading
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BIN = os.path.join(os.environ.get("PIVOT_BUILD_DIR", os.path.join(ROOT, "build")), "bin")
TOPICS = ["SensorState", "GroundTruth", "JointCommand", "RobotState", "GaitReference", "MpcDiagnostics", "ServiceStatus"]
READY_LIMIT_S = 40.0


class StackError(RuntimeError):
    pass


def as_identity(env, keys, identity):
    """The environment of a process with DDS Security identity `identity` of keystore `keys`;
    None: unsecured (PIVOT_INSECURE=1, as `pivot up` without --secure runs the stack), and no
    identity inherited."""
    e = dict(env)
    e.pop("PIVOT_IDENTITY", None)
    if keys:
        e.update(PIVOT_KEYS=keys, PIVOT_IDENTITY=identity)
        e.pop("PIVOT_INSECURE", None)
    else:
        e["PIVOT_INSECURE"] = "1"
    return e


def _copy_lines(src, *sinks):
    """pivot up's output to this terminal and to its log (read for "plant ready")."""
    for line in iter(src.readline, b""):
        for f in sinks:
            f.write(line)
            f.flush()


def _robot_host(out, env):
    """The robot host's namespace prefix and DDS environment (pivot up --standby-host)."""
    with open(os.path.join(out, "logs", "hosts.json")) as f:
        hosts = json.load(f)["hosts"]
    uri = "file://" + os.path.join(ROOT, "deploy", "dds", "unicast.xml")
    e = dict(env, CYCLONEDDS_URI=uri, PIVOT_DDS_ADDRESS=hosts["robot"]["address"], PIVOT_DDS_PEER=hosts["a"]["address"],
             PIVOT_DDS_PEER2=hosts["b"]["address"])
    return ["ip", "netns", "exec", hosts["robot"]["netns"]], e


class StackRun:
    """One walk. start() brings the stack up and the monitor on; wait() until it ends (or
    stop() from another thread or a signal); summary() reads DIR/summary.json."""

    def __init__(self, out, seconds, clock="realtime", domain=0, env=None, keys=None, up_args=(), monitor_args=(), record=False,
                 monitor_host=None, up_log=None, monitor_log=None):
        self.out, self.seconds, self.clock, self.domain = out, seconds, clock, domain
        self.env = dict(env if env is not None else os.environ, PIVOT_DOMAIN=str(domain))
        if keys is None and self.env.get("PIVOT_INSECURE") != "1":  # secure by default, as pivot up: its keystore
            keys = self.env.get("PIVOT_KEYS") or os.path.join(ROOT, "run", "keys")
        self.keys, self.up_args, self.monitor_args, self.record = keys, list(up_args), list(monitor_args), record
        self.monitor_host, self.up_log, self.monitor_log = monitor_host, up_log, monitor_log
        self.sup = self.mon = self.rec = None
        self.stack_failed = False
        self._stopping = threading.Event()

    def start(self):
        logs = os.path.join(self.out, "logs")
        os.makedirs(logs, exist_ok=True)
        secure = ["--secure", "--keys", self.keys] if self.keys else []
        self._up_path = self.up_log if self.up_log and self.up_log != "-" else os.path.join(self.out, "up.log")
        up_file = open(self._up_path, "wb")
        self.sup = subprocess.Popen([sys.executable, os.path.join(ROOT, "deploy", "tools", "pivot_up.py"), "--clock", self.clock,
                                     "--domain", str(self.domain), "--log-dir", logs, "--quiet", *secure, *self.up_args],
                                    stdout=subprocess.PIPE if self.up_log == "-" else up_file, stderr=subprocess.STDOUT, env=self.env)
        if self.up_log == "-":
            threading.Thread(target=_copy_lines, args=(self.sup.stdout, sys.stdout.buffer, up_file), daemon=True).start()
        self._wait_ready()
        if self._stopping.is_set():
            raise StackError("stopped before the walk began")
        prefix, menv = ([], self.env)
        if self.monitor_host == "robot":
            prefix, menv = _robot_host(self.out, self.env)
        menv = dict(as_identity(menv, self.keys, "monitor"), PIVOT_SUPERVISOR_STATUS=os.path.join(logs, "supervisor.status"))
        mon_out = None if self.monitor_log == "-" else open(self.monitor_log or os.path.join(self.out, "monitor.log"), "w")
        self.mon = subprocess.Popen([*prefix, os.path.join(BIN, "pivot_monitor"), "--domain", str(self.domain), "--seconds",
                                     str(self.seconds), "--out", self.out, *self.monitor_args],
                                    stdout=mon_out, stderr=subprocess.STDOUT if mon_out else None, env=menv)
        if self.record:
            self.rec = subprocess.Popen([os.path.join(BIN, "pivot_tap"), "record", "-o", os.path.join(self.out, "recording.mcap"),
                                         "--seconds", str(int(self.seconds) + 30), *TOPICS],
                                        stdout=subprocess.DEVNULL, stderr=open(os.path.join(logs, "record.log"), "w"),
                                        env=as_identity(self.env, self.keys, "tap"))
        return self

    def _wait_ready(self):
        """Until pivot up says the plant is ready (it starts the plant last, once every stage it
        feeds is ready)."""
        deadline = time.monotonic() + READY_LIMIT_S
        while time.monotonic() < deadline:
            if self.sup.poll() is not None:
                raise StackError(f"pivot up exited ({self.sup.returncode}) before the plant was ready: see {self._up_path}")
            try:
                with open(self._up_path, errors="replace") as f:
                    text = f.read()
                    if "plant ready" in text or "waiting for an external plant" in text:  # --plant none: a driver's
                        return
            except FileNotFoundError:
                pass
            if self._stopping.is_set():
                return
            time.sleep(0.2)
        raise StackError(f"the plant was not ready within {READY_LIMIT_S:g} s: see {self._up_path}")

    def stop(self):
        """The walk ends now: the monitor is interrupted (it writes its summary)."""
        self._stopping.set()
        if self.mon and self.mon.poll() is None:
            self.mon.send_signal(signal.SIGINT)

    def wait(self, timeout=None):
        """Until the monitor or the stack ends; then the rest is stopped. The monitor's status,
        1 if the stack stopped first."""
        deadline = None if timeout is None else time.monotonic() + timeout
        rc = 1
        try:
            while True:
                if self.mon.poll() is not None:
                    rc = self.mon.returncode
                    break
                if self.sup.poll() is not None and not self._stopping.is_set():
                    self.stack_failed = True
                    print(f"stack_run: the stack stopped before the walk ended (see {os.path.join(self.out, 'logs')})", file=sys.stderr,
                          flush=True)
                    self.mon.send_signal(signal.SIGINT)
                    self.mon.wait(30)
                    rc = 1
                    break
                if deadline is not None and time.monotonic() > deadline:
                    self.stop()
                    self.mon.wait(30)
                    rc = 1
                    break
                time.sleep(0.05)
        finally:
            self.shut_down()
        return rc

    def shut_down(self):
        for p, sig, limit in ((self.mon, signal.SIGINT, 30), (self.rec, signal.SIGINT, 30), (self.sup, signal.SIGINT, 30)):
            if p is None or p.poll() is not None:
                continue
            p.send_signal(sig)
            try:
                p.wait(limit)
            except subprocess.TimeoutExpired:
                p.terminate()
                try:
                    p.wait(10)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait()
        if self.rec is not None and self.rec.returncode not in (0, -signal.SIGINT, None):
            print(f"stack_run: the recorder reported lost samples (see {os.path.join(self.out, 'logs', 'record.log')})", file=sys.stderr)

    def summary(self):
        with open(os.path.join(self.out, "summary.json")) as f:
            return json.load(f)


def main():
    argv = sys.argv[1:]
    up_args = []
    if "--" in argv:
        i = argv.index("--")
        argv, up_args = argv[:i], argv[i + 1:]
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0], epilog=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True)
    ap.add_argument("--seconds", type=float, default=30)
    ap.add_argument("--clock", choices=["realtime", "lockstep"], default="realtime")
    ap.add_argument("--domain", type=int, default=int(os.environ.get("PIVOT_DOMAIN", "0")))
    ap.add_argument("--keys", help="the keystore (default $PIVOT_KEYS, else run/keys; $PIVOT_INSECURE=1: none)")
    ap.add_argument("--record", action="store_true", help="every stack topic into DIR/recording.mcap")
    ap.add_argument("--monitor-host", choices=["robot"], help="the monitor on the robot host (pivot up --standby-host)")
    ap.add_argument("--up-log", help="pivot up's output (default DIR/up.log; '-': this terminal)")
    ap.add_argument("--monitor-log", help="the monitor's output (default DIR/monitor.log; '-': this terminal)")
    ap.add_argument("--monitor-arg", action="append", default=[], help="passed on to pivot_monitor (repeatable)")
    a = ap.parse_args(argv)
    run_ = StackRun(a.out, a.seconds, clock=a.clock, domain=a.domain, keys=a.keys, up_args=up_args, monitor_args=a.monitor_arg,
                    record=a.record, monitor_host=a.monitor_host, up_log=a.up_log, monitor_log=a.monitor_log)
    signal.signal(signal.SIGINT, lambda *_: run_.stop())
    signal.signal(signal.SIGTERM, lambda *_: run_.stop())
    try:
        run_.start()
    except StackError as e:
        print(f"stack_run: {e}", file=sys.stderr)
        run_.shut_down()
        return 1
    print(f"stack_run: walking; the monitor writes {a.out}", flush=True)
    return run_.wait()


if __name__ == "__main__":
    sys.exit(main())
