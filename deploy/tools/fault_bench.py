#!/usr/bin/python3
"""pivot bench --faults: injected single faults in real-time walks with the standby lane, and what
they cost. Each fault is one `pivot fault STAGE KIND` on a walking stack (pivot up --standby
--fault-injection, the shipped placement), a few seconds after the supervisor repaired the
previous one; every stage of both lanes, separate processes and composed chains, takes every
kind: kill, SIGSTOP 0.1 / 1 / 10 s, garbage 1 s, mute 1 s, starve 1 s; as root, a walk on
three hosts (pivot up --standby-host) takes partitions of 1, 5 and 10 s of each lane's host; a
walk has core 0 taken away 20 x 50 ms (pivot fault core0 stall).

Per stage and kind it prints and writes to DIR/fault_bench.json: faults, falls, damping ticks
(entries of the plant's watchdog or stance-switch damping within 3 s of the fault, and of them
the ones no source could have covered: deploy/tools/damping_events.py), how often
the faulted lane owned the joints, the switch time (the owner's last good command to the
switch, from the plant's log) p50 / max, and the largest torque jump at those switches. Then
the latency of the stack with and without the standby lane (--latency-rounds pairs of walks in
the same command, their order alternating, medians over the rounds), and the machine's floor (pivot_jitter --cores 0,1) beside them. Timing is informative, never
pass/fail; Faults.StandbyLaneSurvivesEveryStageFault is the pass/fail test."""
import argparse
import datetime
import json
import os
import re
import statistics
import subprocess
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import damping_events  # noqa: E402
import pivot_fault  # noqa: E402
import stack_run  # noqa: E402
from pivot_bench import BIN, ROOT, as_identity, run_stack  # noqa: E402

SEPARATE = ["estimator", "planner", "mpc", "estimator-b", "planner-b", "mpc-b"]
COMPOSED = ["chain", "chain-b"]
KINDS = [("kill", None), ("stop", 0.1), ("stop", 1.0), ("stop", 10.0), ("garbage", 1.0), ("mute", 1.0), ("starve", 1.0)]
PARTITIONS = [("mpc", 1.0), ("mpc-b", 1.0), ("estimator", 5.0), ("planner-b", 5.0), ("planner", 10.0), ("estimator-b", 10.0)]
GAP_S = 2.0  # after each fault's repair (pivot fault --wait-repaired: a ready standby again)
REPAIR_GUESS_S = 2.5  # settle + a typical repair, for the length of the walk
REPAIR_LIMIT_S = 40.0


def kind_name(kind, secs):
    return kind if secs is None else f"{kind} {secs:g} s"


def lane_of(stage):
    return "b" if stage.endswith("-b") else "a"


# The plant's switch line (pivot::PlantStage::note_switch): the cause may hold parentheses of its
# own ("outranked (a higher-ranked source is back)"), and the proof counts come before the jump.
SWITCH = re.compile(r"command source switched from '([^']+)' \(((?:[^()]|\([^()]*\))*)\) to '([^']+)' ([0-9.e+-]+) ms after")
# Then (since 2026-12-24) how far apart the two lanes' answers were at the last sample both
# answered: the part of the jump that was the lanes' own difference, not the state moving on.
JUMP = re.compile(r"\), torque jump ([0-9.e+-]+) N m(?:,|$)")
LANES = re.compile(r", the lanes ([0-9.e+-]+) N m apart at the last sample both answered$")


def switch_line(line):
    """{from, cause, to, gap_ms, jump_nm (None at an impact), lanes_nm (None: none in common or not
    logged)} of a switch line, else None."""
    m = SWITCH.search(line)
    if not m:
        return None
    j = JUMP.search(line.rstrip())
    lanes = LANES.search(line.rstrip())
    return {"from": m.group(1), "cause": m.group(2), "to": m.group(3), "gap_ms": float(m.group(4)),
            "jump_nm": float(j.group(1)) if j else None, "lanes_nm": float(lanes.group(1)) if lanes else None}


def plant_events(log_path):
    """(time, kind, fields) of the plant's owner, switch and damping lines."""
    events = []
    for line in open(log_path, errors="replace"):
        try:
            t = datetime.datetime.strptime(line[:23], "%Y-%m-%dT%H:%M:%S.%f").replace(tzinfo=datetime.timezone.utc).timestamp()
        except ValueError:
            continue
        if m := re.search(r"command source: '([^']+)' drives", line):
            events.append((t, "owner", {"to": m.group(1)}))
        elif sw := switch_line(line):
            events.append((t, "switch", sw))
        elif d := damping_events.judge_line(line):
            events.append((t, "damping", {"covered": d["covered"], "why": d["why"]}))
        elif "robot fell at" in line:
            events.append((t, "fell", {}))
    return events


def owner_at(events, t):
    owner = None
    for te, kind, f in events:
        if te > t:
            break
        if kind in ("owner", "switch"):
            owner = f["to"]
    return owner


def schedule(stages, rounds):
    """The faults of one walk: every stage x kind, `rounds` times, stages interleaved so that
    consecutive faults hit different stages."""
    return [(stage, kind, secs) for _ in range(rounds) for kind, secs in KINDS for stage in stages]


def inject(faults, logs, t_ready, record):
    status = os.path.join(logs, "supervisor.status")
    deadline = time.time() + 60
    while time.time() < deadline and not (os.path.exists(status) and "state running" in open(status).read()):
        time.sleep(0.2)
    time.sleep(6)  # walking on the orbit
    t_ready.append(time.time())
    for stage, kind, secs in faults:
        argv = [stage, kind, "--logs", logs] + ([] if secs is None else ["--for", str(secs)])
        t = time.time()
        rc = pivot_fault.main(argv)
        repair = None
        if rc == 0:
            try:
                repair = pivot_fault.wait_repaired(os.path.join(logs, "plant.log"), t, REPAIR_LIMIT_S)
            except pivot_fault.FaultError as e:
                print(f"pivot bench --faults: {stage} {kind}: {e}", file=sys.stderr, flush=True)
        record.append({"stage": stage, "kind": kind_name(kind, secs), "t": t, "rc": rc, "repair_s": repair})
        time.sleep(GAP_S)


def hosts_walk(out, domain, faults, env, keys):
    """The partition faults: pivot up --standby-host (three hosts as network namespaces), the
    monitor on the robot host; the same record as fault_walk."""
    logs = os.path.join(out, "logs")
    seconds = 6 + sum(s + REPAIR_GUESS_S + 4 + GAP_S + 0.5 for _, _, s in faults) + 4
    walk = stack_run.StackRun(out, seconds, domain=domain, env=env, keys=keys, up_args=["--standby-host"], monitor_host="robot",
                              monitor_log=os.path.join(out, "monitor.txt"))
    record, ready = [], []
    try:
        walk.start()
        th = threading.Thread(target=inject, args=(faults, logs, ready, record), daemon=True)
        th.start()
        walk.wait(timeout=seconds * 20 + 60)
        th.join(timeout=60)
    finally:
        walk.shut_down()
    return walk.summary(), judge(record, logs)


def stall_walk(out, domain, env, keys, stalls=20):
    """Core 0 taken away `stalls` times for 50 ms (pivot fault core0 stall) in a walk with the
    standby lane: the plant's misses, late command ticks and backup ticks."""
    logs = os.path.join(out, "logs")
    os.makedirs(logs, exist_ok=True)

    def spin():
        status = os.path.join(logs, "supervisor.status")
        deadline = time.time() + 60
        while time.time() < deadline and not (os.path.exists(status) and "state running" in open(status).read()):
            time.sleep(0.2)
        time.sleep(6)
        pivot_fault.main(["core0", "stall", "--for", "0.05", "--times", str(stalls), "--every", "1"])
    th = threading.Thread(target=spin, daemon=True)
    th.start()
    summary = run_stack(out, domain, "realtime", 6 + stalls + 6, env, keys, up_args=["--standby"])
    th.join(timeout=60)
    return summary


def fault_walk(out, domain, faults, compose, env, keys):
    seconds = 6 + sum((s or 0) + REPAIR_GUESS_S + GAP_S + 0.5 for _, _, s in faults) + 4
    logs = os.path.join(out, "logs")
    os.makedirs(logs, exist_ok=True)
    record, ready = [], []
    th = threading.Thread(target=inject, args=(faults, logs, ready, record), daemon=True)
    th.start()
    up = ["--standby", "--fault-injection"] + (["--compose"] if compose else [])
    summary = run_stack(out, domain, "realtime", seconds, env, keys, up_args=up)
    th.join(timeout=60)
    return summary, judge(record, logs)


def judge(record, logs):
    """Each fault's owner, switch, jump and damping, from the plant's log; a fall charged to the
    last fault before it, the faults after it left out."""
    events = plant_events(os.path.join(logs, "plant.log"))
    for f in record:
        owner = owner_at(events, f["t"])
        f["owned"] = owner is not None and lane_of(owner) == lane_of(f["stage"])
        switch = next((fe for te, k, fe in events if k == "switch" and f["t"] - 0.005 <= te <= f["t"] + 1.5
                       and lane_of(fe["from"]) == lane_of(f["stage"])), None)
        f["switch_ms"] = switch["gap_ms"] if switch and f["owned"] else None
        f["jump_nm"] = switch["jump_nm"] if switch and f["owned"] else None
        f["lanes_nm"] = switch.get("lanes_nm") if switch and f["owned"] else None
        window = (f["t"], f["t"] + 3 + (10 if "10 s" in f["kind"] else 5 if "5 s" in f["kind"] else 1))
        f["damping"] = sum(1 for te, k, _ in events if k == "damping" and window[0] <= te <= window[1])
        # of those, the ones no source could have covered: the live lane stalled too (damping_events.py)
        f["damping_uncovered"] = sum(1 for te, k, e in events if k == "damping" and window[0] <= te <= window[1] and not e["covered"])
    # A fall: charged to the last fault before it; the faults after it hit a fallen robot and are left out.
    fall = next((te for te, k, _ in events if k == "fell"), None)
    for f in record:
        f["fell"] = False
    if fall is not None:
        before = [f for f in record if f["t"] <= fall]
        if before:
            before[-1]["fell"] = True
        record = before
    return record


def table(rows):
    out = []
    keys = sorted({(r["stage"], r["kind"]) for r in rows}, key=lambda k: (k[0], k[1]))
    for stage, kind in keys:
        rs = [r for r in rows if r["stage"] == stage and r["kind"] == kind]
        sw = [r["switch_ms"] for r in rs if r["switch_ms"] is not None]
        jumps = [r["jump_nm"] for r in rs if r["jump_nm"] is not None]
        lanes = [r["lanes_nm"] for r in rs if r.get("lanes_nm") is not None]
        repairs = [r["repair_s"] for r in rs if r.get("repair_s")]
        out.append({"stage": stage, "kind": kind, "faults": len(rs), "falls": sum(r.get("fell", False) for r in rs),
                    "damping": sum(r["damping"] for r in rs), "damping_uncovered": sum(r.get("damping_uncovered", 0) for r in rs),
                    "owned": sum(r["owned"] for r in rs),
                    "switch_ms_p50": statistics.median(sw) if sw else None, "switch_ms_max": max(sw) if sw else None,
                    "jump_nm_max": max(jumps) if jumps else None, "lanes_nm_max": max(lanes) if lanes else None,
                    "repair_s_max": max(repairs) if repairs else None})
    return out


def latency_rounds(a, env, keys):
    """The stack's latency without and with the standby lane: `a.latency_rounds` pairs of walks,
    the pair's order alternating (the shared machine's load drifts over minutes), each figure
    the median over the rounds, and every round's own beside it."""
    walks = {"without standby": [], "with standby": []}
    ups = {"without standby": [], "with standby": ["--standby"]}
    for r in range(a.latency_rounds):
        order = ["without standby", "with standby"] if r % 2 == 0 else ["with standby", "without standby"]
        for name in order:
            print(f"  latency round {r + 1} of {a.latency_rounds}: {name}", flush=True)
            d = os.path.join(a.out, f"latency-{name.replace(' ', '-')}" + (f"-{r + 1}" if r else ""))
            walks[name].append(run_stack(d, a.domain, "realtime", a.latency_seconds, env, keys, up_args=ups[name]))
    lat = {}
    for name, ss in walks.items():
        e2e = [s["hops_us"]["end_to_end"] for s in ss]
        lat[name] = {"end_to_end_us": {"p50": statistics.median(e["p50"] for e in e2e), "p99": statistics.median(e["p99"] for e in e2e),
                                       "max": max(e["max"] for e in e2e), "count": sum(e["count"] for e in e2e)},
                     "rounds": [{"p50": e["p50"], "p99": e["p99"]} for e in e2e],
                     "plant_to_estimator_us_p50": statistics.median(s["hops_us"]["plant_to_estimator"]["p50"] for s in ss),
                     "deadline_misses": sum(s["deadline_misses"] for s in ss), "late_command_ticks": sum(s["late_command_ticks"] for s in ss),
                     "damping_ticks": sum(s["damping_ticks"] for s in ss), "minutes": len(ss) * a.latency_seconds / 60}
    return lat


def main():
    ap = argparse.ArgumentParser(prog="pivot bench --faults", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--faults", action="store_true", help="(the mode's flag, as pivot bench passes it)")
    ap.add_argument("--out", default=os.path.join(ROOT, "run", time.strftime("faults-%Y%m%d-%H%M%S")))
    ap.add_argument("--domain", type=int, default=int(os.environ.get("PIVOT_DOMAIN", "0")))
    ap.add_argument("--rounds", type=int, default=2, help="each stage x kind this many times on separate processes (composed: +1)")
    ap.add_argument("--latency-seconds", type=float, default=30, help="each latency walk")
    ap.add_argument("--latency-rounds", type=int, default=3, help="pairs of latency walks without and with the standby lane")
    ap.add_argument("--insecure", action="store_true", help="the walks without DDS Security (by default each is secured)")
    ap.add_argument("--latency-only", action="store_true", help="only the latency walks without and with the standby lane and the "
                    "machine's floor (the standby lane's cost; no faults): DIR/standby_cost.json")
    ap.add_argument("--rejudge", metavar="DIR", help="judge a run's faults again from its plant logs (DIR/fault_bench.json and "
                    "DIR/{separate,composed,partition}/logs), rewrite its table and print it; nothing is run")
    a = ap.parse_args()
    if a.rejudge:
        return rejudge(a.rejudge)
    if not 1 <= a.rounds <= 10:
        print("pivot bench --faults: --rounds must be 1..10", file=sys.stderr)
        return 2
    if not 1 <= a.latency_rounds <= 10:
        print("pivot bench --faults: --latency-rounds must be 1..10", file=sys.stderr)
        return 2
    os.makedirs(a.out, exist_ok=True)
    env = dict(os.environ)
    env.setdefault("CYCLONEDDS_URI", "file://" + os.path.join(ROOT, "deploy", "dds", "loopback.xml"))
    env.pop("PIVOT_PLACEMENT", None)
    keys = None  # secured by default, as every command: a keystore of the bench's own
    if a.insecure:
        env["PIVOT_INSECURE"] = "1"
    else:
        keys = os.path.join(a.out, "keys")
        subprocess.run([sys.executable, os.path.join(ROOT, "deploy", "tools", "pivot_keys.py"), "init", "--force", "--dir", keys],
                       check=True, stdout=subprocess.DEVNULL, env=env)
    if a.latency_only:
        return report_cost(latency_rounds(a, env, keys), machine_floor(a.out, env), a.out)
    rows, walks = [], []
    plan = [("separate", SEPARATE, a.rounds, False), ("composed", COMPOSED, a.rounds + 1, True)]
    total = sum(len(stages) * len(KINDS) * r for _, stages, r, _ in plan)
    done = 0
    for name, stages, rounds, compose in plan:
        faults = schedule(stages, rounds)
        print(f"pivot bench --faults: {name}: {len(faults)} faults in one walk ({done} of {total} done)", flush=True)
        summary, record = fault_walk(os.path.join(a.out, name), a.domain, faults, compose, env, keys)
        rows += [dict(r, wiring=name) for r in record]
        walks.append({"wiring": name, "faults": len(record), "steps": summary["steps"], "fallen": summary["fallen"],
                      "fall_reason": summary.get("fall_reason", ""), "damping_ticks": summary["damping_ticks"],
                      "source_switches": summary["source_switches"], "service_restarts": summary.get("service_restarts")})
        done += len(record)
        print(f"  {summary['steps']} steps, fallen {summary['fallen']}, damping ticks {summary['damping_ticks']}, "
              f"{summary['source_switches']} switches", flush=True)
    if os.geteuid() == 0:
        faults = [(stage, "partition", secs) for _ in range(a.rounds) for stage, secs in PARTITIONS]
        print(f"pivot bench --faults: partitions: {len(faults)} faults in one walk on three hosts (pivot up --standby-host)", flush=True)
        summary, record = hosts_walk(os.path.join(a.out, "partition"), a.domain, faults, env, keys)
        rows += [dict(r, wiring="hosts") for r in record]
        walks.append({"wiring": "hosts", "faults": len(record), "steps": summary["steps"], "fallen": summary["fallen"],
                      "fall_reason": summary.get("fall_reason", ""), "damping_ticks": summary["damping_ticks"],
                      "source_switches": summary["source_switches"], "service_restarts": summary.get("service_restarts")})
        print(f"  {summary['steps']} steps, fallen {summary['fallen']}, damping ticks {summary['damping_ticks']}, "
              f"{summary['source_switches']} switches", flush=True)
    else:
        print("pivot bench --faults: partitions left out (they need root for network namespaces)", flush=True)
    print("pivot bench --faults: core 0 taken away 20 x 50 ms (pivot fault core0 stall)", flush=True)
    st = stall_walk(os.path.join(a.out, "stall"), a.domain, env, keys)
    stall = {k: st.get(k) for k in ("steps", "fallen", "damping_ticks", "source_switches", "deadline_misses", "late_command_ticks",
                                     "backup_ticks", "sim_seconds")}
    print(f"  {json.dumps(stall)}", flush=True)
    print("pivot bench --faults: latency without and with the standby lane, and the machine's floor", flush=True)
    lat = latency_rounds(a, env, keys)
    floor = machine_floor(a.out, env)
    result = {"faults": len(rows), "walks": walks, "table": table(rows), "rows": rows, "latency": lat, "core0_stalls": stall,
              "machine_floor": floor}
    return report(result, a.out)


def machine_floor(out, env):
    """The machine's own lateness beside the walks: pivot_jitter --cores 0,1 for 20 s."""
    jitter_json = os.path.join(out, "jitter.json")
    subprocess.run([os.path.join(BIN, "pivot_jitter"), "--seconds", "20", "--cores", "0,1", "--json", jitter_json], check=True, env=env,
                   stdout=subprocess.DEVNULL)
    with open(jitter_json) as f:
        return json.load(f)


WIRING_DIRS = {"separate": "separate", "composed": "composed", "hosts": "partition"}


def rejudge(out):
    """The faults of a run judged again from its plant logs (a judge fixed after the run)."""
    with open(os.path.join(out, "fault_bench.json")) as f:
        result = json.load(f)
    rows = []
    for wiring, d in WIRING_DIRS.items():
        record = [{k: r[k] for k in ("stage", "kind", "t", "rc", "repair_s")} for r in result["rows"] if r["wiring"] == wiring]
        if record:
            rows += [dict(r, wiring=wiring) for r in judge(record, os.path.join(out, d, "logs"))]
    result["rows"], result["table"] = rows, table(rows)
    return report(result, out)


def report(result, out):
    """Writes OUT/fault_bench.json and prints its tables."""
    rows, walks, lat, stall, floor = result["rows"], result["walks"], result["latency"], result["core0_stalls"], result["machine_floor"]
    with open(os.path.join(out, "fault_bench.json"), "w") as f:
        json.dump(result, f, indent=2)
    print(f"\n{'stage':<12} {'fault':<12} {'n':>3} {'falls':>5} {'damp':>4} {'owned':>5} {'switch p50':>10} {'max [ms]':>8} {'jump max [N m]':>14} {'lanes max':>9} {'repair max [s]':>14}")
    for r in result["table"]:
        fmt = lambda v, w: f"{v:{w}.1f}" if v is not None else f"{'-':>{w}}"
        print(f"{r['stage']:<12} {r['kind']:<12} {r['faults']:>3} {r['falls']:>5} {r['damping']:>4} {r['owned']:>5} "
              f"{fmt(r['switch_ms_p50'], 10)} {fmt(r['switch_ms_max'], 8)} {fmt(r['jump_nm_max'], 14)} {fmt(r.get('lanes_nm_max'), 9)} {fmt(r['repair_s_max'], 14)}")
    sw = [r["switch_ms"] for r in rows if r["switch_ms"] is not None]
    rep = [r["repair_s"] for r in rows if r.get("repair_s")]
    unrepaired = sum(1 for r in rows if r["rc"] == 0 and r.get("repair_s") is None)
    print(f"repairs (a ready standby again): p50 {statistics.median(rep) if rep else 0:.2f} s, max {max(rep, default=0):.2f} s over {len(rep)}; "
          f"{unrepaired} not repaired within {REPAIR_LIMIT_S:g} s")
    print(f"\n{len(rows)} faults: {sum(w['fallen'] for w in walks)} falls, {sum(w['damping_ticks'] for w in walks)} damping ticks "
          f"in {sum(r['damping'] for r in rows)} events ({sum(r.get('damping_uncovered', 0) for r in rows)} with every source stalled or failed); "
          f"switch p50 {statistics.median(sw) if sw else 0:.1f} ms, max {max(sw, default=0):.1f} ms over {len(sw)} switches of an owning lane")
    print_latency(lat)
    print(f"core 0 stalled 20 x 50 ms: {json.dumps(stall)}")
    print(f"machine floor (pivot_jitter --cores 0,1): {json.dumps(floor)[:300]}")
    print(f"wrote {os.path.join(out, 'fault_bench.json')}")
    return 0


def report_cost(lat, floor, out):
    """--latency-only: writes OUT/standby_cost.json and prints the latency lines."""
    with open(os.path.join(out, "standby_cost.json"), "w") as f:
        json.dump({"latency": lat, "machine_floor": floor}, f, indent=2)
    print_latency(lat)
    print(f"machine floor (pivot_jitter --cores 0,1): {json.dumps(floor)[:300]}")
    print(f"wrote {os.path.join(out, 'standby_cost.json')}")
    return 0


def print_latency(lat):
    for name, v in lat.items():
        e = v["end_to_end_us"]
        rounds = ", ".join(f"{r['p50']:.0f}/{r['p99']:.0f}" for r in v.get("rounds", []))
        print(f"latency {name:<16} p50 {e['p50']:.1f} us  p99 {e['p99']:.1f} us (median of rounds {rounds})  "
              f"deadline misses {v['deadline_misses'] / v['minutes']:.0f}/min  late commands {v['late_command_ticks']}  damping ticks {v['damping_ticks']}")
    if "without standby" in lat and "with standby" in lat:
        w, s = lat["without standby"]["end_to_end_us"], lat["with standby"]["end_to_end_us"]
        print(f"the standby lane's cost: p50 {100 * (s['p50'] / w['p50'] - 1):+.1f} %, p99 {100 * (s['p99'] / w['p99'] - 1):+.1f} %")


if __name__ == "__main__":
    sys.exit(main())
