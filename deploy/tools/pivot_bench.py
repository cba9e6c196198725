#!/usr/bin/python3
"""pivot bench: one table and DIR/bench.json with every cost figure of the stack on this machine.
  1. compute per tick (one-process wiring): ODE step, estimator, planner, MPC, the QP in use and
     the literal dense QP of [PA eq. 33] by Ipopt on the same problems, both binned by horizon N;
  2. the bare DDS round trip (pivot_ddsping, SensorState samples) - the floor;
  3. end-to-end sensor->command latency over DDS through all stages (the stack in real time);
  4. the lockstep real-time factor (the stack as fast as it can go).
Timing is informative, never pass/fail: this machine is shared and noisy."""
import argparse
import json
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BIN = os.path.join(os.environ.get("PIVOT_BUILD_DIR", os.path.join(ROOT, "build")), "bin")


def as_identity(env, keys, name):
    """The environment of a process with DDS Security identity `name` of keystore `keys` (None: unsecured)."""
    e = dict(env)
    e.pop("PIVOT_IDENTITY", None)
    if keys:
        e.update(PIVOT_KEYS=keys, PIVOT_IDENTITY=name)
    return e


def cpu_seconds(pid):
    """User + system CPU time of a process so far [s]."""
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def run_stack(out, domain, clock, seconds, env, keys=None, bridge=None):
    """pivot up + pivot_monitor for `seconds` of simulated time; returns the monitor's summary.
    bridge: None, "idle" (pivot_bridge running, no client) or "client" (plus the Foxglove
    reference client subscribed to SensorState, GroundTruth and the scene)."""
    os.makedirs(os.path.join(out, "logs"), exist_ok=True)
    e = dict(env, PIVOT_DOMAIN=str(domain))
    side = []
    if bridge:
        port = str(18000 + domain)
        side.append(subprocess.Popen([os.path.join(BIN, "pivot_bridge"), "--domain", str(domain), "--port", port],
                                     stdout=open(os.path.join(out, "logs", "bridge.log"), "w"), stderr=subprocess.STDOUT, env=e))
        if bridge == "client":
            node_dir = os.path.join(ROOT, "tests", "bridge", "node")
            if not os.path.isdir(os.path.join(node_dir, "node_modules")):
                subprocess.run(["npm", "ci", "--no-audit", "--no-fund", "--loglevel=error"], cwd=node_dir, check=True)
            time.sleep(3)  # the bridge advertises what discovery shows
            side.append(subprocess.Popen(["node", "client.mjs", f"ws://127.0.0.1:{port}", str(seconds + 5),
                                          os.path.join(out, "client.json")], cwd=node_dir, stdout=subprocess.DEVNULL,
                                         stderr=subprocess.STDOUT))
    secure = ["--secure", "--keys", keys] if keys else []
    sup = subprocess.Popen([sys.executable, os.path.join(ROOT, "deploy", "tools", "pivot_up.py"), "--clock", clock,
                            "--domain", str(domain), "--log-dir", os.path.join(out, "logs"), "--quiet", *secure],
                           stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT, env=e)
    try:
        cpu0, t0 = (cpu_seconds(side[0].pid), time.monotonic()) if side else (0, 0)
        mon = subprocess.run([os.path.join(BIN, "pivot_monitor"), "--domain", str(domain), "--seconds", str(seconds),
                              "--out", out], stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT,
                             env=as_identity(e, keys, "monitor"), timeout=seconds * 20 + 60)
        bridge_cpu = (cpu_seconds(side[0].pid) - cpu0) / (time.monotonic() - t0) if side else None
    finally:
        for p in reversed(side):
            p.terminate()
            p.wait(10)
        sup.terminate()
        sup.wait(30)
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    if bridge_cpu is not None:
        summary["bridge_cpu_fraction"] = bridge_cpu
    return summary


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=os.path.join(ROOT, "run", time.strftime("bench-%Y%m%d-%H%M%S")))
    ap.add_argument("--steps", type=int, default=20, help="walking steps of the compute benchmark")
    ap.add_argument("--seconds", type=float, default=15, help="simulated seconds of each stack run")
    ap.add_argument("--domain", type=int, default=int(os.environ.get("PIVOT_DOMAIN", "0")))
    ap.add_argument("--bridge", action="store_true",
                    help="also run the real-time stack with pivot_bridge idle and with a Foxglove client (its cost)")
    ap.add_argument("--secure", action="store_true",
                    help="also measure the round trip and the real-time stack under DDS Security (a keystore of its own)")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    env = dict(os.environ)
    env.setdefault("CYCLONEDDS_URI", "file://" + os.path.join(ROOT, "deploy", "dds", "loopback.xml"))

    print(f"pivot bench: 1/4 compute per tick ({a.steps} walking steps, one process)", flush=True)
    subprocess.run([os.path.join(BIN, "pivot_bench"), "--out", os.path.join(a.out, "compute"), "--steps", str(a.steps)],
                   check=True, env=env)
    with open(os.path.join(a.out, "compute", "bench.json")) as f:
        bench = json.load(f)

    keys = None
    if a.secure:
        keys = os.path.join(a.out, "keys")
        subprocess.run([sys.executable, os.path.join(ROOT, "deploy", "tools", "pivot_keys.py"), "init", "--force", "--dir", keys],
                       check=True, stdout=subprocess.DEVNULL, env=env)
        for name, pub, sub in (("ping", "PivotPing", "PivotPong"), ("pong", "PivotPong", "PivotPing")):
            subprocess.run([sys.executable, os.path.join(ROOT, "deploy", "tools", "pivot_keys.py"), "add", name, "--dir", keys,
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

    def latency(rt):
        return {"p50": rt["latency_us_p50"], "p99": rt["latency_us_p99"], "max": rt.get("latency_us_max", 0),
                "control_rate_hz": rt["control_rate_hz"], "deadline_misses": rt["deadline_misses"], "steps": rt["steps"],
                "fallen": rt["fallen"]}

    print("pivot bench: 2/4 bare DDS round trip (ping-pong of SensorState samples)", flush=True)
    bench["dds_round_trip_us"] = round_trip(None, "ddsping.json")
    if keys:
        print("pivot bench: 2/4 ... and again under DDS Security (authenticated, encrypted)", flush=True)
        bench["secure_dds_round_trip_us"] = round_trip(keys, "ddsping_secure.json")

    print(f"pivot bench: 3/4 the stack in real time ({a.seconds} s): sensor->command latency through all stages", flush=True)
    bench["end_to_end_latency_us"] = latency(run_stack(os.path.join(a.out, "realtime"), a.domain, "realtime", a.seconds, env))
    if keys:
        print(f"pivot bench: 3/4 ... and again under DDS Security ({a.seconds} s)", flush=True)
        bench["secure_end_to_end_latency_us"] = latency(
            run_stack(os.path.join(a.out, "realtime_secure"), a.domain, "realtime", a.seconds, env, keys))

    if a.bridge:
        for mode in ("idle", "client"):
            print(f"pivot bench: 3/4 ... and with pivot_bridge ({mode}) ({a.seconds} s)", flush=True)
            r = run_stack(os.path.join(a.out, f"realtime_bridge_{mode}"), a.domain, "realtime", a.seconds, env, bridge=mode)
            bench[f"bridge_{mode}_end_to_end_latency_us"] = dict(latency(r), bridge_cpu_fraction=r["bridge_cpu_fraction"])

    print(f"pivot bench: 4/4 the stack in lockstep ({a.seconds} s simulated, as fast as it goes)", flush=True)
    ls = run_stack(os.path.join(a.out, "lockstep"), a.domain, "lockstep", a.seconds, env)
    bench["lockstep"] = {"real_time_factor": ls["real_time_factor"], "steps": ls["steps"], "fallen": ls["fallen"],
                         "sim_seconds": ls["sim_seconds"]}
    bench["machine"] = {"cpus": os.cpu_count(), "load_avg_1m": os.getloadavg()[0]}
    with open(os.path.join(a.out, "bench.json"), "w") as f:
        json.dump(bench, f, indent=2)

    print("\n%-34s %10s %10s %10s" % ("figure", "p50", "p99", "max"))
    for k in ("ode_step_us", "estimator_us", "planner_us", "mpc_tick_us", "qp_us", "qp_closed_form_us", "qp_bounded_us",
              "qp_bounded_iterations", "qp_dense_ipopt_us", "qp_dense_ipopt_iterations"):
        v = bench[k]
        print("%-34s %10.2f %10.2f %10.2f" % (k, v["p50"], v["p99"], v["max"]))
    d, e = bench["dds_round_trip_us"], bench["end_to_end_latency_us"]
    print("%-34s %10.1f %10.1f %10.1f" % ("dds_round_trip_us (floor)", d["p50"], d["p99"], d["max"]))
    print("%-34s %10.1f %10.1f %10.1f" % ("end_to_end_latency_us (3 hops)", e["p50"], e["p99"], e["max"]))
    if keys:
        sd, se = bench["secure_dds_round_trip_us"], bench["secure_end_to_end_latency_us"]
        print("%-34s %10.1f %10.1f %10.1f   (x%.2f / x%.2f of the unsecured p50 / p99 above)" % (
            "secure dds_round_trip_us", sd["p50"], sd["p99"], sd["max"], sd["p50"] / d["p50"], sd["p99"] / d["p99"]))
        print("%-34s %10.1f %10.1f %10.1f   (x%.2f / x%.2f; %d deadline misses, fallen %s)" % (
            "secure end_to_end_latency_us", se["p50"], se["p99"], se["max"], se["p50"] / e["p50"], se["p99"] / e["p99"],
            se["deadline_misses"], se["fallen"]))
    for mode in ("idle", "client"):
        b = bench.get(f"bridge_{mode}_end_to_end_latency_us")
        if b:
            print("%-34s %10.1f %10.1f %10.1f   (x%.2f / x%.2f; bridge %.1f %% of a core; %d deadline misses)" % (
                f"end_to_end, bridge {mode}", b["p50"], b["p99"], b["max"], b["p50"] / e["p50"], b["p99"] / e["p99"],
                100 * b["bridge_cpu_fraction"], b["deadline_misses"]))
    print("%-34s %10.2f   (%d steps in %.1f s simulated)" % ("lockstep_real_time_factor", bench["lockstep"]["real_time_factor"],
                                                             bench["lockstep"]["steps"], bench["lockstep"]["sim_seconds"]))
    print("%-34s %10.1f Hz, %d deadline misses, %d steps, fallen %s" % ("realtime control rate", e["control_rate_hz"],
                                                                       e["deadline_misses"], e["steps"], e["fallen"]))
    print(f"\nwrote {os.path.join(a.out, 'bench.json')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
