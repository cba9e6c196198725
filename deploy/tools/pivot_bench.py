#!/usr/bin/python3
"""pivot bench: one table and DIR/bench.json with every cost figure of the stack on this machine.
  1. compute per tick (one-process wiring): ODE step, estimator, planner, MPC, the QP in use and
     the literal dense QP of [PA eq. 33] by Ipopt on the same problems, both binned by horizon N;
  2. the floors: the machine's own (pivot_jitter: a 1 kHz timer's lateness and misses, a
     spinning core's gaps), the bare DDS round trip with the stack's types (pivot_ddsping) and
     Cyclone's ddsperf paced at 1 kHz with a listener and with a waitset pong;
  3. end-to-end sensor->command latency over DDS through all stages, per hop (the stack in real
     time), and the latency histogram (DIR/latency_histogram.png);
  4. the lockstep real-time factor (the stack as fast as it can go);
  5. with --levers: each latency lever on its own (delivery, reference pairing, placement,
     shared memory, composition), one real-time and one lockstep run each, in one table.
With --compose, sections 3 and 4 run the controller stages in one process (pivot up --compose).
Timing is informative, never pass/fail: this machine is shared and noisy."""
import argparse
import json
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BIN = os.path.join(os.environ.get("PIVOT_BUILD_DIR", os.path.join(ROOT, "build")), "bin")
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import stack_run  # noqa: E402
from stack_run import as_identity  # noqa: E402,F401  (fault_bench's too)


SHM_URI = "file://" + os.path.join(ROOT, "deploy", "dds", "loopback_shm.xml")
HOP_ROWS = [("plant_to_estimator", "plant -> estimator"), ("estimator_compute", "estimator compute"),
            ("estimator_to_planner", "estimator -> planner"), ("planner_compute", "planner compute"),
            ("mpc_inputs", "MPC inputs complete"), ("mpc_compute", "MPC compute"), ("mpc_to_plant", "MPC -> plant"),
            ("end_to_end", "end to end"), ("mpc_to_monitor", "MPC -> monitor"), ("end_to_end_monitor", "end to end, monitor")]


def ddsperf(env, domain, pong_mode, seconds=8, security=None):
    """Cyclone's own ping/pong of 12-byte samples, ping paced at 1 kHz; the pong answers in a
    listener or from a waitset thread. Medians over the per-second reports (the first left out)
    of their p50 and p99 round trip [us]. `security`: a <Security> section (pivot keys xml) for
    both ends."""
    e = dict(env)
    if security:
        e["CYCLONEDDS_URI"] = env["CYCLONEDDS_URI"] + "," + security
    pong = subprocess.Popen(["ddsperf", "-i", str(domain), "-D", str(seconds + 3), "pong", pong_mode],
                            stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT, env=e)
    time.sleep(0.5)
    out = subprocess.run(["ddsperf", "-i", str(domain), "-D", str(seconds), "ping", "1000Hz"], capture_output=True, text=True,
                         env=e, timeout=seconds + 30).stdout
    pong.terminate()
    pong.wait(10)
    p50s, p99s = [], []
    for line in out.splitlines():
        f = line.split()
        if "50%" in f and "99%" in f:
            p50s.append(float(f[f.index("50%") + 1].rstrip("us")))
            p99s.append(float(f[f.index("99%") + 1].rstrip("us")))
    p50s, p99s = p50s[1:], p99s[1:]
    med = lambda v: sorted(v)[len(v) // 2] if v else 0.0
    return {"p50": med(p50s), "p99": med(p99s), "p99_worst_second": max(p99s) if p99s else 0.0, "seconds": len(p50s),
            "mode": f"ping 1000Hz, pong {pong_mode}"}


def cpu_seconds(pid):
    """User + system CPU time of a process so far [s]."""
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def run_stack(out, domain, clock, seconds, env, keys=None, bridge=None, up_args=(), monitor_args=()):
    """One walk through the stack harness (stack_run.py) for `seconds` of simulated time;
    returns the monitor's summary. bridge: None, "idle" (pivot_bridge running, no client) or
    "client" (plus the Foxglove reference client subscribed to SensorState, GroundTruth and the
    scene), with the bridge's CPU share in the summary."""
    os.makedirs(os.path.join(out, "logs"), exist_ok=True)
    e = dict(env, PIVOT_DOMAIN=str(domain))
    if "--shm" in up_args:
        e["CYCLONEDDS_URI"] = SHM_URI  # pivot up --shm's config, for the monitor too
    side = []
    if bridge:
        port = str(18000 + domain)
        token_file = os.path.join(out, "logs", "bridge.token")
        side.append(subprocess.Popen([os.path.join(BIN, "pivot_bridge"), "--domain", str(domain), "--port", port, "--token-file", token_file],
                                     stdout=open(os.path.join(out, "logs", "bridge.log"), "w"), stderr=subprocess.STDOUT, env=e))
        if bridge == "client":
            node_dir = os.path.join(ROOT, "tests", "bridge", "node")
            if not os.path.isdir(os.path.join(node_dir, "node_modules")):
                subprocess.run(["npm", "ci", "--no-audit", "--no-fund", "--loglevel=error"], cwd=node_dir, check=True)
            time.sleep(3)  # the bridge advertises what discovery shows
            with open(token_file) as f:
                token = f.read().strip()
            side.append(subprocess.Popen(["node", "client.mjs", f"ws://127.0.0.1:{port}/?token={token}", str(seconds + 5),
                                          os.path.join(out, "client.json")], cwd=node_dir, stdout=subprocess.DEVNULL,
                                         stderr=subprocess.STDOUT))
    walk = stack_run.StackRun(out, seconds, clock=clock, domain=domain, env=e, keys=keys, up_args=up_args, monitor_args=monitor_args,
                              monitor_log=os.path.join(out, "monitor.txt"))
    try:
        walk.start()
        cpu0, t0 = (cpu_seconds(side[0].pid), time.monotonic()) if side else (0, 0)
        walk.wait(timeout=seconds * 20 + 60)
        bridge_cpu = (cpu_seconds(side[0].pid) - cpu0) / (time.monotonic() - t0) if side else None
    finally:
        walk.shut_down()
        for p in reversed(side):
            p.terminate()
            p.wait(10)
    summary = walk.summary()
    if bridge_cpu is not None:
        summary["bridge_cpu_fraction"] = bridge_cpu
    return summary


def latency_figures(rt, minutes):
    """The bench.json entry of a real-time run: end-to-end latency, misses, per-hop table."""
    return {"p50": rt["latency_us_p50"], "p99": rt["latency_us_p99"], "max": rt.get("latency_us_max", 0),
            "control_rate_hz": rt["control_rate_hz"], "deadline_misses": rt["deadline_misses"],
            "deadline_misses_per_minute": rt["deadline_misses"] / minutes if minutes else 0, "steps": rt["steps"],
            "fallen": rt["fallen"], "hops_us": rt.get("hops_us", {}), "measured_at": rt.get("latency_measured_at", "monitor"),
            "late_command_ticks": rt.get("late_command_ticks", 0), "backup_ticks": rt.get("backup_ticks", 0)}


# Each lever on its own on top of the design before it ("before"), then the shipped default.
BEFORE = {"PIVOT_DELIVERY": "waitset", "PIVOT_REFERENCE_PAIRING": "same_sample", "PIVOT_PLACEMENT": "off"}
LEVERS = [
    ("before", "waitsets, planner on the path, no placement", BEFORE, []),
    ("listener", "+ listener delivery", dict(BEFORE, PIVOT_DELIVERY="listener"), []),
    ("step_start", "+ planner off the path (step_start)", dict(BEFORE, PIVOT_REFERENCE_PAIRING="step_start"), []),
    ("placement", "+ cores, SCHED_FIFO, mlockall", dict(BEFORE, PIVOT_PLACEMENT=""), []),
    ("idle_poll", "+ cores kept out of idle halt", dict(BEFORE, PIVOT_IDLE_POLL="0,1"), []),
    ("shm", "+ shared memory (iceoryx)", BEFORE, ["--shm"]),
    ("compose", "+ one process (pivot_chain)", BEFORE, ["--compose"]),
    ("default", "shipped default (deploy/config)", {}, []),
    ("default_receive_at_80", "default, plant's receive threads at its own 80", {"PIVOT_RECEIVE_FIFO": "0"}, []),
    ("default_backup_tick", "default + backup tick on core 1", {"PIVOT_BACKUP_TICK": "1"}, []),
    ("default_idle_poll", "default + cores kept out of idle halt", {"PIVOT_IDLE_POLL": "0,1"}, []),
    ("default_shm", "default + shared memory", {}, ["--shm"]),
    ("default_compose", "default + one process (pivot_chain)", {}, ["--compose"]),
]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=os.path.join(ROOT, "run", time.strftime("bench-%Y%m%d-%H%M%S")))
    ap.add_argument("--steps", type=int, default=20, help="walking steps of the compute benchmark")
    ap.add_argument("--seconds", type=float, default=15, help="simulated seconds of each stack run")
    ap.add_argument("--domain", type=int, default=int(os.environ.get("PIVOT_DOMAIN", "0")))
    ap.add_argument("--bridge", action="store_true",
                    help="also run the real-time stack with pivot_bridge idle and with a Foxglove client (its cost)")
    ap.add_argument("--compose", action="store_true",
                    help="sections 3 and 4 with estimator, planner and MPC in one process (pivot up --compose)")
    ap.add_argument("--levers", action="store_true",
                    help="also measure each latency lever on its own (about 4 minutes more; docs/performance.md)")
    ap.add_argument("--secure", action="store_true", help="(the default) the secured runs beside the unsecured reference")
    ap.add_argument("--no-secure", action="store_true",
                    help="leave out the round trip and the real-time stack under DDS Security (ENCRYPT with origin "
                         "authentication, the default keystore, and ENCRYPT alone; keystores of their own)")
    a = ap.parse_args()
    a.secure = not a.no_secure
    os.makedirs(a.out, exist_ok=True)
    env = dict(os.environ)
    env.setdefault("CYCLONEDDS_URI", "file://" + os.path.join(ROOT, "deploy", "dds", "loopback.xml"))
    env["PIVOT_INSECURE"] = "1"  # the reference runs are unsecured, on purpose; the secured ones are --secure

    print(f"pivot bench: 1/5 compute per tick ({a.steps} walking steps, one process)", flush=True)
    subprocess.run([os.path.join(BIN, "pivot_bench"), "--out", os.path.join(a.out, "compute"), "--steps", str(a.steps)],
                   check=True, env=env)
    with open(os.path.join(a.out, "compute", "bench.json")) as f:
        bench = json.load(f)

    keys = keys_encrypt = None
    if a.secure:
        keys, keys_encrypt = os.path.join(a.out, "keys"), os.path.join(a.out, "keys_encrypt_only")
        for k, extra in ((keys, []), (keys_encrypt, ["--no-origin-auth"])):
            subprocess.run([sys.executable, os.path.join(ROOT, "deploy", "tools", "pivot_keys.py"), "init", "--force", "--dir", k,
                            *extra], check=True, stdout=subprocess.DEVNULL, env=env)
            for name, pub, sub in (("ping", "PivotPing", "PivotPong"), ("pong", "PivotPong", "PivotPing"),
                                   ("ddsperf", "DDSPerf*@*", "DDSPerf*")):
                subprocess.run([sys.executable, os.path.join(ROOT, "deploy", "tools", "pivot_keys.py"), "add", name, "--dir", k,
                                "--publish", pub, "--subscribe", sub], check=True, stdout=subprocess.DEVNULL, env=env)

    def round_trip(k, name):
        pong = subprocess.Popen([os.path.join(BIN, "pivot_ddsping"), "pong", "--domain", str(a.domain), "--seconds", "30"],
                                stderr=subprocess.DEVNULL, env=as_identity(env, k, "pong"))
        ping_json = os.path.join(a.out, name)
        subprocess.run([os.path.join(BIN, "pivot_ddsping"), "ping", "--domain", str(a.domain), "--count", "3000",
                        "--json", ping_json], check=True, env=as_identity(env, k, "ping"))
        pong.terminate()
        pong.wait(10)
        with open(ping_json) as f:
            return json.load(f)

    print("pivot bench: 2/5 the floors: this machine's timer and cores (pivot_jitter, 30 s)", flush=True)
    jitter_json = os.path.join(a.out, "jitter.json")
    subprocess.run([os.path.join(BIN, "pivot_jitter"), "--seconds", "20", "--cores", "0,1", "--json", jitter_json], check=True, env=env)
    with open(jitter_json) as f:
        bench["machine_floor"] = json.load(f)
    print("pivot bench: 2/5 ... the bare DDS round trip with the stack's types (pivot_ddsping, SensorState)", flush=True)
    bench["dds_round_trip_us"] = round_trip(None, "ddsping.json")
    if keys:
        print("pivot bench: 2/5 ... and again under DDS Security (authenticated, encrypted)", flush=True)
        bench["secure_dds_round_trip_us"] = round_trip(keys, "ddsping_secure.json")
    print("pivot bench: 2/5 ... Cyclone's ddsperf, ping 1 kHz, pong in a listener / a waitset (8 s each)", flush=True)
    bench["ddsperf_listener_round_trip_us"] = ddsperf(env, a.domain, "listener")
    bench["ddsperf_waitset_round_trip_us"] = ddsperf(env, a.domain, "waitset")
    if keys:
        print("pivot bench: 2/5 ... and ddsperf on a secured domain (identity ddsperf, pivot keys xml)", flush=True)
        sec = subprocess.run([sys.executable, os.path.join(ROOT, "deploy", "tools", "pivot_keys.py"), "xml", "ddsperf", "--dir", keys],
                             check=True, capture_output=True, text=True, env=env).stdout.strip()
        bench["secure_ddsperf_listener_round_trip_us"] = ddsperf(env, a.domain, "listener", security=sec)

    minutes = a.seconds / 60
    stack_args = ["--compose"] if a.compose else []  # sections 3 and 4: the controller stages in one process
    bench["composed"] = a.compose
    rt_monitor = ["--fifo", "60"]  # the observer's arrival stamps are not delayed by a SCHED_FIFO stack
    print(f"pivot bench: 3/5 the stack in real time ({a.seconds} s): sensor->command latency, per hop", flush=True)
    rt_dir = os.path.join(a.out, "realtime")
    bench["end_to_end_latency_us"] = latency_figures(run_stack(rt_dir, a.domain, "realtime", a.seconds, env, up_args=stack_args,
                                                               monitor_args=rt_monitor), minutes)
    # the reference right after the stack run (the goal: p99 <= 3x this)
    bench["ddsperf_listener_after_us"] = ddsperf(env, a.domain, "listener")
    if keys:
        print(f"pivot bench: 3/5 ... and again under DDS Security, ENCRYPT with origin authentication (the default; {a.seconds} s)",
              flush=True)
        bench["secure_end_to_end_latency_us"] = latency_figures(
            run_stack(os.path.join(a.out, "realtime_secure"), a.domain, "realtime", a.seconds, env, keys, up_args=stack_args,
                      monitor_args=rt_monitor),
            minutes)
        print(f"pivot bench: 3/5 ... and under DDS Security, ENCRYPT alone ({a.seconds} s)", flush=True)
        bench["secure_encrypt_only_end_to_end_latency_us"] = latency_figures(
            run_stack(os.path.join(a.out, "realtime_secure_encrypt_only"), a.domain, "realtime", a.seconds, env, keys_encrypt,
                      up_args=stack_args, monitor_args=rt_monitor),
            minutes)

    if a.bridge:
        for mode in ("idle", "client"):
            print(f"pivot bench: 3/5 ... and with pivot_bridge ({mode}) ({a.seconds} s)", flush=True)
            r = run_stack(os.path.join(a.out, f"realtime_bridge_{mode}"), a.domain, "realtime", a.seconds, env, bridge=mode, up_args=stack_args,
                          monitor_args=rt_monitor)
            bench[f"bridge_{mode}_end_to_end_latency_us"] = dict(latency_figures(r, minutes), bridge_cpu_fraction=r["bridge_cpu_fraction"])

    print(f"pivot bench: 4/5 the stack in lockstep ({a.seconds} s simulated, as fast as it goes)", flush=True)
    ls = run_stack(os.path.join(a.out, "lockstep"), a.domain, "lockstep", a.seconds, env, up_args=stack_args)
    ls_light = run_stack(os.path.join(a.out, "lockstep_light"), a.domain, "lockstep", a.seconds, env, up_args=stack_args,
                         monitor_args=["--light"])
    bench["lockstep"] = {"real_time_factor": ls_light["running_real_time_factor"],
                         "real_time_factor_watched": ls["running_real_time_factor"],
                         "real_time_factor_with_startup": ls_light["real_time_factor"], "steps": ls_light["steps"],
                         "fallen": ls_light["fallen"], "sim_seconds": ls_light["sim_seconds"], "hops_us": ls.get("hops_us", {})}

    levers = {}
    if a.levers:
        for n, (key, label, lever_env, up_args) in enumerate(LEVERS, 1):
            print(f"pivot bench: 5/5 lever {n}/{len(LEVERS)}: {label} (real time {a.seconds} s, lockstep {a.seconds} s)", flush=True)
            e = dict(env)
            for k in (*BEFORE, "PIVOT_IDLE_POLL", "PIVOT_RECEIVE_FIFO", "PIVOT_BACKUP_TICK"):
                e.pop(k, None)
            e.update(lever_env)
            folder = os.path.join(a.out, "levers", key)
            rt = run_stack(os.path.join(folder, "realtime"), a.domain, "realtime", a.seconds, e, up_args=up_args,
                           monitor_args=rt_monitor)
            lk = run_stack(os.path.join(folder, "lockstep"), a.domain, "lockstep", a.seconds, e, up_args=up_args,
                           monitor_args=["--light"])
            levers[key] = dict(latency_figures(rt, minutes), label=label, lockstep_real_time_factor=lk["running_real_time_factor"],
                               lockstep_fallen=lk["fallen"])
        bench["levers"] = levers

    bench["machine"] = {"cpus": os.cpu_count(), "load_avg_1m": os.getloadavg()[0]}
    with open(os.path.join(a.out, "bench.json"), "w") as f:
        json.dump(bench, f, indent=2)
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import latency_figure
    runs = [("stack, real time (" + os.path.basename(rt_dir) + ")", rt_dir)]
    if levers:
        colour = {key: f"C{n % 10}" for n, (key, _, _, _) in enumerate(LEVERS)}  # one colour per lever, in every figure
        runs = [(levers[k]["label"], os.path.join(a.out, "levers", k, "realtime"), colour.get(k, "k"))
                for k in ("before", "listener", "default", "default_backup_tick", "default_idle_poll", "default_shm", "default_compose")
                if k in levers]
    latency_figure.draw(runs, os.path.join(a.out, "latency_histogram.png"))

    print("\n%-34s %10s %10s %10s" % ("figure", "p50", "p99", "max"))
    for k in ("ode_step_us", "estimator_us", "planner_us", "mpc_tick_us", "qp_us", "qp_closed_form_us", "qp_bounded_us",
              "qp_bounded_iterations", "qp_dense_ipopt_us", "qp_dense_ipopt_iterations"):
        v = bench[k]
        print("%-34s %10.2f %10.2f %10.2f" % (k, v["p50"], v["p99"], v["max"]))
    m = bench["machine_floor"]
    print("\nthe floors:")
    print("  1 kHz timer, nothing else running   late p50 %.1f us, p99 %.1f us, max %.0f us; %.0f misses per minute" % (
        m["timer_late_us_p50"], m["timer_late_us_p99"], m["timer_late_us_max"], m["timer_deadline_misses_per_minute"]))
    print("  spinning core (SCHED_FIFO)          %.0f gaps > 1 ms per minute, longest %.0f us (the core taken away)" % (
        m["spin_gaps_over_1ms_per_minute"], m["spin_longest_gap_us"]))
    if "two_cores_either_misses_per_minute" in m:
        print("  1 kHz timer on both cores at once   %.0f misses per minute with both late at once (core 0 alone: %.0f): the floor "
              "of a tick served by either core" % (m["two_cores_either_misses_per_minute"], m["two_cores_first_misses_per_minute"]))
    d, e = bench["dds_round_trip_us"], bench["end_to_end_latency_us"]
    print("%-36s %10.1f %10.1f %10.1f" % ("  pivot_ddsping round trip (waitset)", d["p50"], d["p99"], d["max"]))
    for k in ("ddsperf_listener_round_trip_us", "ddsperf_waitset_round_trip_us", "ddsperf_listener_after_us"):
        r = bench[k]
        print("%-36s %10.1f %10.1f   (worst second p99 %.1f; %s%s)" % ("  ddsperf round trip", r["p50"], r["p99"], r["p99_worst_second"],
                                                                     r["mode"], ", right after the stack run" if k.endswith("after_us") else ""))
    ref = bench["ddsperf_listener_after_us"]["p99"]
    print("\nthe stack in real time (%.0f s): end to end (at the %s) p50 %.1f us, p99 %.1f us, max %.1f us; p99 = %.2f x ddsperf's "
          "paced listener p99 (%.1f us)" % (a.seconds, e["measured_at"], e["p50"], e["p99"], e["max"], e["p99"] / ref if ref else 0, ref))
    print("  %.1f Hz, %d deadline misses (%.1f per minute), %d ticks stepped before their command arrived, %d ticks served by "
          "the backup, %d steps, fallen %s" % (e["control_rate_hz"], e["deadline_misses"], e["deadline_misses_per_minute"],
                                               e["late_command_ticks"], e["backup_ticks"], e["steps"], e["fallen"]))
    print("\n%-24s %10s %10s %10s   %10s %10s" % ("per hop [us]", "p50", "p99", "max", "lockstep p50", "p99"))
    for key, name in HOP_ROWS:
        h, l = e["hops_us"].get(key, {}), bench["lockstep"]["hops_us"].get(key, {})
        print("  %-22s %10.1f %10.1f %10.1f   %10.1f %10.1f" % (name, h.get("p50", 0), h.get("p99", 0), h.get("max", 0),
                                                           l.get("p50", 0), l.get("p99", 0)))
    if keys:
        sd, se = bench["secure_dds_round_trip_us"], bench["secure_end_to_end_latency_us"]
        print("%-34s %10.1f %10.1f %10.1f   (x%.2f / x%.2f of the unsecured p50 / p99 above)" % (
            "secure dds_round_trip_us", sd["p50"], sd["p99"], sd["max"], sd["p50"] / d["p50"], sd["p99"] / d["p99"]))
        sp, up_ = bench["secure_ddsperf_listener_round_trip_us"], bench["ddsperf_listener_round_trip_us"]
        print("%-34s %10.1f %10.1f %10s   (x%.2f / x%.2f of ddsperf unsecured)" % (
            "secure ddsperf listener", sp["p50"], sp["p99"], "", sp["p50"] / max(up_["p50"], 1e-9), sp["p99"] / max(up_["p99"], 1e-9)))
        for label, key in (("secure end_to_end_latency_us", "secure_end_to_end_latency_us"),
                           ("  ENCRYPT alone", "secure_encrypt_only_end_to_end_latency_us")):
            se = bench[key]
            print("%-34s %10.1f %10.1f %10.1f   (x%.2f / x%.2f; %d deadline misses, fallen %s)" % (
                label, se["p50"], se["p99"], se["max"], se["p50"] / e["p50"], se["p99"] / e["p99"], se["deadline_misses"], se["fallen"]))
    for mode in ("idle", "client"):
        b = bench.get(f"bridge_{mode}_end_to_end_latency_us")
        if b:
            print("%-34s %10.1f %10.1f %10.1f   (x%.2f / x%.2f; bridge %.1f %% of a core; %d deadline misses)" % (
                f"end_to_end, bridge {mode}", b["p50"], b["p99"], b["max"], b["p50"] / e["p50"], b["p99"] / e["p99"],
                100 * b["bridge_cpu_fraction"], b["deadline_misses"]))
    lsd = bench["lockstep"]
    print("\nlockstep real-time factor %.2f (%d steps in %.1f s simulated, start-up left out; %.2f while pivot_monitor watches "
          "every hop; %.2f with start-up)" % (lsd["real_time_factor"], lsd["steps"], lsd["sim_seconds"], lsd["real_time_factor_watched"],
                                              lsd["real_time_factor_with_startup"]))
    if levers:
        print("\n%-48s %8s %8s %8s %12s %10s %10s %10s" % ("lever (each on its own)", "p50 us", "p99 us", "max us", "misses/min",
                                                          "late cmds", "backup", "lockstep x"))
        for key, _, _, _ in LEVERS:
            v = levers[key]
            print("%-48s %8.1f %8.1f %8.0f %12.1f %10d %10d %10.2f" % (
                v["label"], v["p50"], v["p99"], v["max"], v["deadline_misses_per_minute"], v["late_command_ticks"],
                v.get("backup_ticks", 0), v["lockstep_real_time_factor"]))
    print(f"\nfigure: {os.path.join(a.out, 'latency_histogram.png')}")
    print(f"\nwrote {os.path.join(a.out, 'bench.json')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
