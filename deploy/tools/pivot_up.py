#!/usr/bin/python3
"""pivot up: the supervisor. Starts the services of a launch file in order, waits until each
reports ready on ServiceStatus (its heartbeats, seen through pivot_status_watch), kills a service
whose heartbeats stop (hung) and restarts services that die or hang (policy, backoff and a
sliding-window budget from the launch file; decisions in supervision.py), writes one log file
per service, prints its status, and on Ctrl-C / SIGTERM stops everything."""
import argparse
import atexit
import ctypes
import os
import queue
import shutil
import signal
import subprocess
import sys
import threading
import time

import yaml

import netns_hosts
import pivot_keys
from supervision import Policy, Supervision

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PR_SET_PDEATHSIG = 1
STATUS_LINE_PERIOD_S = 5.0  # when stdout is not a terminal


class LaunchError(Exception):
    pass


def resolve_config(name):
    """A config file as the C++ tools find it: the path if it exists, else deploy/config/NAME."""
    if os.path.exists(name):
        return os.path.abspath(name)
    path = os.path.join(os.environ.get("PIVOT_CONFIG_DIR", os.path.join(ROOT, "deploy", "config")), name)
    if not os.path.exists(path):
        raise LaunchError(f"no config file {name} (nor {path})")
    return path


def terrain_mjcf(terrain, log_dir):
    """The MuJoCo model for a terrain (pivot_mjcf), beside the run's logs; its path."""
    build = os.environ.get("PIVOT_BUILD_DIR", os.path.join(ROOT, "build"))
    out = os.path.join(os.path.dirname(os.path.abspath(log_dir)), "mujoco_terrain.xml")
    r = subprocess.run([os.path.join(build, "bin", "pivot_mjcf"), "-o", out, "--terrain", terrain], capture_output=True, text=True)
    if r.returncode != 0:
        raise LaunchError(f"--terrain: pivot_mjcf failed: {r.stderr.strip()}")
    return out


def load_launch(path, clock, plant, standby=False, plant_args=(), compose=False, terrain=None, mjcf=None, seed=None):
    if standby and plant == "mujoco":
        # It reads JointCommand in partition primary only and writes no SensorState_b (docs/hardware.md).
        raise LaunchError("--standby needs a plant with the standby arbitration (ode or model): the MuJoCo plant obeys the "
                          "primary lane only and writes no SensorState_b for lane b (docs/hardware.md)")
    try:
        with open(path) as f:
            doc = yaml.safe_load(f)
    except OSError as e:
        raise LaunchError(f"{path}: cannot read: {e.strerror}")
    except yaml.YAMLError as e:
        raise LaunchError(f"{path}: YAML error: {e}")
    if not isinstance(doc, dict) or not isinstance(doc.get("services"), list) or not doc["services"]:
        raise LaunchError(f"{path}: needs a non-empty 'services' list")
    unknown = set(doc) - {"restart", "ready_timeout_s", "liveness_timeout_s", "services"}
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
        bad = set(s) - {"name", "command", "ready", "role", "components", "lane", "cpus", "standby_env", "engines"}
        if bad:
            raise LaunchError(f"{path}: services[{i}] ({s['name']}): unknown keys {sorted(bad)}")
        if not isinstance(s["command"], list) or not s["command"]:
            raise LaunchError(f"{path}: services[{i}] ({s['name']}): 'command' must be a non-empty list")
        if s.get("role") not in (None, "plant", "composed"):
            raise LaunchError(f"{path}: services[{i}] ({s['name']}): role must be plant or composed, got {s.get('role')!r}")
        lane = str(s.get("lane", ""))
        if lane and not (len(lane) <= 8 and all(c.isdigit() or "a" <= c <= "z" for c in lane)):
            raise LaunchError(f"{path}: services[{i}] ({s['name']}): lane must be 1..8 characters a-z, 0-9, got {lane!r}")
        if (s.get("role") == "composed") != ("components" in s):
            raise LaunchError(f"{path}: services[{i}] ({s['name']}): a composed service lists its components, and only it")
        if s.get("role") == "composed" and not compose:
            continue
        if compose and any(s["name"] in (c.get("components") or []) for c in doc["services"] if isinstance(c, dict)):
            continue  # run as a component of the composed process
        if plant == "none" and s.get("role") == "plant":
            continue
        engines = s.get("engines", ["ode", "model"]) if s.get("role") == "plant" else []
        if not isinstance(engines, list) or not set(engines) <= {"ode", "model", "mujoco"} or ("engines" in s and s.get("role") != "plant"):
            raise LaunchError(f"{path}: services[{i}] ({s['name']}): engines (a plant's) must list ode, model or mujoco")
        if s.get("role") == "plant" and plant not in engines:
            continue  # another engine's plant (pivot up --plant ode|model|mujoco)
        if lane and not standby:
            continue
        engine = plant if plant in ("ode", "model") else "ode"
        build = os.environ.get("PIVOT_BUILD_DIR", os.path.join(ROOT, "build"))
        cmd = [str(c).replace("${clock}", clock).replace("${engine}", engine).replace("${build}", build) for c in s["command"]]
        if s.get("role") == "plant" and terrain:
            if "mujoco" in engines:  # the MuJoCo plant's ground is in its MJCF: one generated for the terrain
                if not mjcf:
                    raise LaunchError("--terrain: the MuJoCo plant needs an MJCF generated for it")
                cmd = [mjcf if c.endswith("/share/pivot_biped.xml") else c for c in cmd]
            else:
                cmd += ["--terrain", terrain]
        exe = os.path.join(build, "bin", cmd[0])
        if not os.path.exists(exe):
            raise LaunchError(f"{path}: services[{i}] ({s['name']}): {exe} not found (deploy/pivot build)")
        cmd[0] = exe
        senv = s.get("standby_env") or {}
        if not isinstance(senv, dict) or not all(isinstance(k, str) and k.isupper() and k.replace("_", "").isalnum() for k in senv):
            raise LaunchError(f"{path}: services[{i}] ({s['name']}): standby_env must map NAMES_LIKE_THIS to values")
        if s.get("role") == "plant" and seed is not None:
            if "mujoco" not in engines:
                raise LaunchError("--seed: only the MuJoCo plant perturbs its start (pivot sim --seed perturbs the ODE plant's)")
            cmd += ["--seed", str(seed)]
        if s.get("role") == "plant" and plant_args:
            if "mujoco" in engines:
                raise LaunchError("--plant-robot / --plant-scale / --contact / --noise: the MuJoCo plant simulates its MJCF "
                                  "(deploy/pivot mjcf --robot FILE; its feet are always frictional; its sensors are exact)")
            cmd += list(plant_args)  # model error: --robot FILE / --robot-scale LIST to the plant only
        services.append({"name": s["name"], "cmd": cmd, "ready": s.get("ready", "status"), "role": s.get("role"),
                         "components": [str(c) for c in s.get("components") or []], "lane": lane,
                         "cpus": str(s.get("cpus", "")),
                         "env": {k: str(v) for k, v in senv.items()} if standby else {}})
    bad = set(restart) - {"policy", "max_restarts", "window_s", "backoff_s", "backoff_max_s"}
    if bad:
        raise LaunchError(f"{path}: restart: unknown keys {sorted(bad)}")
    try:
        pol = Policy(restart=policy, max_restarts=int(restart.get("max_restarts", 5)),
                     window_s=float(restart.get("window_s", 60.0)), backoff_s=float(restart.get("backoff_s", 0.5)),
                     backoff_max_s=float(restart.get("backoff_max_s", 8.0)),
                     ready_timeout_s=float(doc.get("ready_timeout_s", 15)),
                     liveness_timeout_s=float(doc.get("liveness_timeout_s", 2.0)))
    except (TypeError, ValueError) as e:
        raise LaunchError(f"{path}: bad number: {e}")
    if pol.liveness_timeout_s <= 0 or pol.window_s <= 0 or pol.max_restarts < 0:
        raise LaunchError(f"{path}: liveness_timeout_s and restart.window_s must be > 0, restart.max_restarts >= 0")
    return {"policy": pol, "services": services}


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
        self.proc = subprocess.Popen(self.spec.get("prefix", []) + self.spec["cmd"], stdout=log, stderr=subprocess.STDOUT, env=self.env,
                                     preexec_fn=die_with_parent, cwd=ROOT)
        self.started = time.time()
        log.close()

    def log_says_ready(self):
        """For `ready: "text"` services (no ServiceStatus): the text in the log of this start."""
        with open(self.log_path) as f:
            return self.spec["ready"] in f.read().split("--- start")[-1]

    def stop(self, grace=3.0):
        if self.proc and self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(grace)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()


class StatusWatch:
    """pivot_status_watch in a child process; its lines (heartbeats) on a queue."""

    def __init__(self, env, log_dir, prefix=()):
        exe = os.path.join(os.environ.get("PIVOT_BUILD_DIR", os.path.join(ROOT, "build")), "bin", "pivot_status_watch")
        self.lines = queue.Queue()
        self.log = open(os.path.join(log_dir, "status_watch.log"), "a")
        self.proc = subprocess.Popen([*prefix, exe], stdout=subprocess.PIPE, stderr=self.log, env=env, preexec_fn=die_with_parent,
                                     text=True, bufsize=1)
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self):
        for line in self.proc.stdout:
            f = line.split()
            if len(f) == 5:
                try:
                    self.lines.put((f[0], int(f[1]), f[2].lower(), time.monotonic()))  # RUNNING -> running
                except ValueError:
                    pass

    def drain(self, sup):
        while True:
            try:
                name, pid, state, t = self.lines.get_nowait()
            except queue.Empty:
                return
            sup.heartbeat(name, pid, state, t)

    def stop(self):
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(3)
            except subprocess.TimeoutExpired:
                self.proc.kill()


def start_roudi(log_dir):
    """iceoryx's RouDi daemon for --shm: one per machine; started here (and stopped with the
    stack) unless one runs already. None: one was running; False: it could not start."""
    if subprocess.run(["pgrep", "-x", "iox-roudi"], stdout=subprocess.DEVNULL).returncode == 0:
        print("pivot up: --shm: using the iox-roudi already running", flush=True)
        return None
    exe = shutil.which("iox-roudi")
    if not exe:
        print("pivot up: --shm needs iox-roudi (Debian package iceoryx: deploy/pivot setup installs it)", file=sys.stderr)
        return False
    os.makedirs(log_dir, exist_ok=True)
    log = open(os.path.join(log_dir, "roudi.log"), "w")
    p = subprocess.Popen([exe], stdout=log, stderr=subprocess.STDOUT)
    for _ in range(100):
        time.sleep(0.05)
        with open(os.path.join(log_dir, "roudi.log")) as f:
            if "RouDi is ready" in f.read():
                print(f"pivot up: --shm: iox-roudi started (pid {p.pid})", flush=True)
                return p
        if p.poll() is not None:
            break
    print(f"pivot up: iox-roudi did not start (see {log_dir}/roudi.log)", file=sys.stderr)
    p.kill()
    return False


def secure_mode(a, env):
    """Secure by default: every service with its own identity of the keystore. --insecure (or
    $PIVOT_INSECURE=1) runs without DDS Security and warns at every start; --secure overrides
    $PIVOT_INSECURE."""
    if a.secure:
        return True
    if a.insecure or env.get("PIVOT_INSECURE") == "1":
        network = not os.path.basename(env["CYCLONEDDS_URI"].rstrip("/")).startswith("loopback")  # loopback.xml, loopback_shm.xml
        where = "a network DDS config: any host that reaches the domain" if network else "any program on this host"
        print(f"pivot up: WARNING: INSECURE (--insecure / PIVOT_INSECURE=1): DDS Security is off; {where} can read every "
              "topic and command the robot (docs/security.md)", file=sys.stderr, flush=True)
        return False
    return True


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--launch", default=os.path.join(ROOT, "deploy", "launch", "stack.yaml"))
    ap.add_argument("--plant", default="ode", choices=["ode", "model", "mujoco", "none"],
                    help="ode: the ODE plant; model: the paper's hybrid model (RK4 + impact map); mujoco: the MuJoCo plant "
                         "(services/mujoco_plant, written against docs/hardware.md); none: an external plant")
    ap.add_argument("--clock", default="realtime", choices=["realtime", "lockstep"])
    ap.add_argument("--domain", type=int, default=None)
    ap.add_argument("--log-dir", default=None)
    ap.add_argument("--seconds", type=float, default=0, help="stop after this long (0: until Ctrl-C)")
    ap.add_argument("--quiet", action="store_true", help="no live status line")
    ap.add_argument("--standby", action="store_true",
                    help="also start the services of the standby lane (a second estimator, planner and MPC, or chain, "
                         "on the other core; the plant obeys one lane, the other takes over in the tick it misses)")
    ap.add_argument("--standby-host", action="store_true",
                    help="--standby with the plant, lane a and lane b each on its own host: three network namespaces "
                         "joined by a bridge (needs root; deploy/tools/netns_hosts.py), so pivot fault STAGE partition "
                         "can cut one host off")
    ap.add_argument("--fault-injection", action="store_true",
                    help="arm every stage's fault switch ($PIVOT_FAULT_INJECTION=1): pivot fault STAGE garbage|mute")
    ap.add_argument("--secure", action="store_true",
                    help="DDS Security, the default: every service with its own identity of the keystore (docs/security.md); "
                         "overrides $PIVOT_INSECURE")
    ap.add_argument("--insecure", action="store_true", help="without DDS Security (warns): any program on the domain can command the robot")
    ap.add_argument("--shm", action="store_true",
                    help="Cyclone's shared memory (iceoryx) for the fixed-size topics: deploy/dds/loopback_shm.xml, "
                         "iox-roudi started if none runs; needs --insecure (docs/performance.md)")
    ap.add_argument("--compose", action="store_true",
                    help="estimator, planner and MPC as components of one process (pivot_chain), each with its own "
                         "participant and ServiceStatus; secured as the one identity chain (docs/performance.md)")
    ap.add_argument("--plant-robot", default=None, metavar="FILE",
                    help="model error: the plant simulates this robot file, the controller keeps robot.yaml")
    ap.add_argument("--plant-scale", action="append", default=[], metavar="LIST",
                    help="model error: factors on the plant's robot only, e.g. torso_mass=1.1,femur_length=0.95")
    ap.add_argument("--contact", choices=("pinned", "frictional"), default=None,
                    help="the ODE plant's feet: frictional (plant.yaml's default, unilateral Coulomb contact) or pinned "
                         "(the paper's pivot)")
    ap.add_argument("--terrain", default=None, metavar="FILE",
                    help="the ground (docs/terrain.md): a terrain file, e.g. terrain/steps_down_5cm.yaml (deploy/config); "
                         "the controller is never told it")
    ap.add_argument("--seed", type=int, default=None, metavar="N",
                    help="--plant mujoco: the start perturbed from its keyframe, joint velocities +-10 %% (docs/hardware.md)")
    ap.add_argument("--noise", default=None, metavar="FILE",
                    help="sensor noise on the plant's sensors: a noise file, e.g. noise/consumer.yaml (deploy/config); "
                         "the estimator reads the noisy sensors (the ODE and model plants)")
    ap.add_argument("--controller", default=None, metavar="NAME",
                    help="the controller the planner and the MPC host: default | paper | alip_footstep | blind, or a "
                         "controller file (deploy/config); both read it from $PIVOT_CONTROLLER (docs/controller.md)")
    ap.add_argument("--keys", default=os.environ.get("PIVOT_KEYS", pivot_keys.DEFAULT_DIR), help="keystore (pivot keys init)")
    a = ap.parse_args()
    a.standby = a.standby or a.standby_host
    try:
        plant_args = (["--robot", os.path.abspath(a.plant_robot)] if a.plant_robot else []) + \
            (["--robot-scale", ",".join(a.plant_scale)] if a.plant_scale else []) + \
            (["--contact", a.contact] if a.contact else []) + \
            (["--noise", resolve_config(a.noise)] if a.noise else [])
        log_dir = a.log_dir or os.path.join(ROOT, "run", time.strftime("up-%Y%m%d-%H%M%S"), "logs")
        os.makedirs(log_dir, exist_ok=True)
        terrain = mjcf = None
        if a.terrain:
            terrain = resolve_config(a.terrain)  # LaunchError names the file
            if a.plant == "mujoco":
                mjcf = terrain_mjcf(terrain, log_dir)
        if a.controller:  # fail here, not in two services at once
            bare = "/" not in a.controller and "." not in a.controller
            resolve_config("controller.yaml" if a.controller == "default" else a.controller + ".yaml" if bare else a.controller)
        launch = load_launch(a.launch, a.clock, a.plant, a.standby, plant_args, a.compose, terrain, mjcf, a.seed)
    except LaunchError as e:
        print(f"pivot up: {e}", file=sys.stderr)
        return 3
    env = dict(os.environ)
    roudi = None
    if a.controller:
        env["PIVOT_CONTROLLER"] = a.controller
    env.setdefault("CYCLONEDDS_URI", "file://" + os.path.join(ROOT, "deploy", "dds", "loopback.xml"))
    secure = secure_mode(a, env)
    if a.shm:
        if secure:
            print("pivot up: --shm needs --insecure: shared memory bypasses DDS Security's access control and encryption",
                  file=sys.stderr)
            return 2
        shm_uri = "file://" + os.path.join(ROOT, "deploy", "dds", "loopback_shm.xml")
        if env["CYCLONEDDS_URI"] not in (shm_uri, "file://" + os.path.join(ROOT, "deploy", "dds", "loopback.xml")):
            print(f"pivot up: --shm uses {shm_uri}, but CYCLONEDDS_URI is {env['CYCLONEDDS_URI']}", file=sys.stderr)
            return 2
        env["CYCLONEDDS_URI"] = shm_uri
        roudi = start_roudi(a.log_dir or os.path.join(ROOT, "run"))
        if roudi is False:
            return 3
    env.setdefault("CYCLONEDDS_URI", "file://" + os.path.join(ROOT, "deploy", "dds", "loopback.xml"))
    env.pop("PIVOT_IDENTITY", None)
    if a.fault_injection:
        env["PIVOT_FAULT_INJECTION"] = "1"
    else:
        env.pop("PIVOT_FAULT_INJECTION", None)
    if a.domain is not None:
        env["PIVOT_DOMAIN"] = str(a.domain)
    if a.clock == "lockstep":
        # Lockstep runs flat out: SCHED_FIFO there would starve every other process on the
        # machine (monitor, recorder, the shell); cores and priorities are for real time.
        env["PIVOT_PLACEMENT"] = "off"
    names = [s["name"] for s in launch["services"]]
    if secure:
        keys = os.path.abspath(a.keys)
        bad = [f"identity {n}: {p}" for n in [*names, "supervisor"] for p in pivot_keys.problems(keys, n)]
        if bad:
            print("pivot up: --secure: the keystore " + keys + " would be refused:\n  " + "\n  ".join(bad) +
                  "\n  (deploy/pivot keys init makes one; keys add NAME for an identity of your own)", file=sys.stderr)
            return 3
        env["PIVOT_KEYS"] = keys
        env.pop("PIVOT_INSECURE", None)
    else:
        env["PIVOT_INSECURE"] = "1"
    security = "" if secure else "INSECURE  "  # on the status line
    identity_env = lambda name: {**env, "PIVOT_IDENTITY": name} if secure else env

    def service_env(spec):
        e = dict(identity_env(spec["name"]))
        if spec["lane"]:
            e["PIVOT_LANE"] = spec["lane"]
        if spec["cpus"]:
            e["PIVOT_CPUS"] = spec["cpus"]
        e.update(spec.get("env", {}))  # standby_env, with --standby
        return e
    hosts = None
    if a.standby_host:
        try:
            hosts = netns_hosts.Hosts(os.getpid())
        except netns_hosts.HostsError as e:
            print(f"pivot up: --standby-host: {e}", file=sys.stderr)
            return 3
        atexit.register(hosts.destroy)  # whatever way pivot up ends
        hosts.write(os.path.join(log_dir, "hosts.json"))
        for spec in launch["services"]:
            spec["host"] = "robot" if spec["role"] == "plant" else "b" if spec["lane"] else "a"
            spec["prefix"] = hosts.prefix(spec["host"])
        print("pivot up: --standby-host: " + ", ".join(f"{h} {v['netns']} ({v['address']})" for h, v in hosts.hosts.items()) +
              f" (ip netns exec {hosts.hosts['robot']['netns']} ... to watch the robot host)", flush=True)

    def host_env(spec, e):
        return {**e, **hosts.env(spec["host"])} if hosts else e
    services = [Service(s, log_dir, host_env(s, service_env(s))) for s in launch["services"]]
    policy = launch["policy"]
    sup = Supervision(policy, [s.spec["name"] for s in services],
                      components={s["name"]: s["components"] for s in launch["services"] if s["components"]})
    watch = StatusWatch({**identity_env("supervisor"), **hosts.env("robot")} if hosts else identity_env("supervisor"), log_dir,
                        hosts.prefix("robot") if hosts else ())
    stopping = []

    def on_signal(sig, _):
        stopping.append(sig)

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    status_file = os.path.join(log_dir, "supervisor.status")

    def write_status(state):
        with open(status_file, "w") as f:
            f.write(f"state {state}\nrestarts {sum(sup.services[s.spec['name']].total_restarts for s in services)}\n")
            for s in services:
                h = sup.services[s.spec["name"]]
                f.write(f"{s.spec['name']} pid {s.proc.pid if s.proc else 0} restarts {h.total_restarts} hangs {h.hangs}\n")

    def shutdown(code):
        for s in reversed(services):
            s.stop()
        watch.stop()
        if hosts:
            hosts.destroy()
        if roudi:
            roudi.terminate()
            roudi.wait(5)
        write_status("stopped")
        total = sum(h.total_restarts for h in sup.services.values())
        print(f"\npivot up: stopped ({total} restarts); logs in {log_dir}", flush=True)
        return code

    def start(s):
        s.start()
        sup.started(s.spec["name"], s.proc.pid, time.monotonic())

    def ready(s):
        if s.spec["ready"] == "status":
            return sup.is_ready(s.spec["name"])
        return s.log_says_ready()

    print(f"pivot up: logs in {log_dir}", flush=True)
    for s in services:
        start(s)
        while not ready(s):
            watch.drain(sup)
            if s.proc.poll() is not None or sup.startup_failed(s.spec["name"], time.monotonic()) or stopping:
                break
            time.sleep(0.02)
        if stopping:
            return shutdown(0)
        if not ready(s):
            how = "exited" if s.proc.poll() is not None else f"sent no ServiceStatus heartbeat within {policy.ready_timeout_s:g} s"
            print(f"pivot up: {s.spec['name']} did not become ready ({how}; see {s.log_path}):", file=sys.stderr)
            with open(s.log_path) as f:
                print("".join(f.readlines()[-10:]), file=sys.stderr)
            return shutdown(1)
        print(f"pivot up: {s.spec['name']} ready (pid {s.proc.pid})", flush=True)
    if a.plant == "none":
        print("pivot up: --plant none: waiting for an external plant (a hardware driver) to publish SensorState", flush=True)
    write_status("running")
    t0 = time.time()
    interactive, last_line = sys.stdout.isatty(), 0.0
    pending = {}  # name -> (time of the planned restart)
    failures = {}  # name -> "hung" | "not ready" for a process the supervisor killed
    ended = set()  # exited, not to be restarted (policy)
    while not stopping:
        if a.seconds and time.time() - t0 > a.seconds:
            break
        watch.drain(sup)
        now = time.monotonic()
        for name in sup.hung(now):
            s = next(x for x in services if x.spec["name"] == name)
            if name in failures or s.proc.poll() is not None:
                continue
            print(f"\npivot up: {name}: no ServiceStatus heartbeat for {sup.silent_for(name, now):.1f} s (hung?): killing pid {s.proc.pid}",
                  flush=True)
            failures[name] = "hung"
            s.proc.kill()
        for s in services:
            name = s.spec["name"]
            if name in ended:
                continue
            if name in pending:
                if now >= pending[name]:
                    del pending[name]
                    start(s)
                    print(f"\npivot up: restarted {name} (restart {sup.services[name].total_restarts}, pid {s.proc.pid})", flush=True)
                    write_status("running")
                continue
            if s.spec["ready"] == "status" and not sup.is_ready(name) and s.proc.poll() is None and name not in failures \
                    and sup.startup_failed(name, now):
                print(f"\npivot up: {name}: no ServiceStatus heartbeat within {policy.ready_timeout_s:g} s of its start: killing",
                      flush=True)
                failures[name] = "not ready"
                s.proc.kill()
            rc = s.proc.poll()
            if rc is None:
                continue
            failure = failures.pop(name, None)
            print(f"\npivot up: {name} " + (f"killed ({failure})" if failure else f"exited with status {rc}"), flush=True)
            d = sup.exited(name, rc, now, failure)
            if d.give_up:
                print(f"pivot up: {name}: {d.reason}; giving up", file=sys.stderr)
                return shutdown(1)
            if d.restart:
                pending[name] = now + d.delay_s
                write_status("running")
            else:
                ended.add(name)
        if not a.quiet:
            line = "  ".join(f"{s.spec['name']}:{'up' if s.proc.poll() is None else 'down'}({sup.services[s.spec['name']].total_restarts})"
                             for s in services)
            if interactive:  # one status line rewritten in place
                print(f"\rpivot up: {time.time() - t0:7.1f} s  {security}{line}   ", end="", flush=True)
            elif time.time() - last_line >= STATUS_LINE_PERIOD_S:  # a log file: a whole line now and then
                print(f"pivot up: {time.time() - t0:7.1f} s  {security}{line}", flush=True)
                last_line = time.time()
        time.sleep(0.05)
    return shutdown(0)


if __name__ == "__main__":
    sys.exit(main())
