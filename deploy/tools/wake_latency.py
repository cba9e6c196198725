#!/usr/bin/env python3
"""How long each thread on a core waited to run once woken, and what held the core: an ftrace of
the scheduler (sched_waking, sched_switch, softirq entry/exit) read per thread class (name and
priority: recvUC/p17 is a Cyclone DDS receive thread at SCHED_FIFO 82). Found the standby lane's
p99 cost (docs/operations.md "What the standby lane still costs").

  wake_latency.py record --seconds S [--cpu 0] --out TRACE   (root, tracefs) the core's trace, while a walk runs
  wake_latency.py TRACE [--cpu 0] [--worst CLASS]            the table; --worst: the 4 longest waits of CLASS

Classes are printed by number of wake-ups: wake -> run p50 / p99 / p99.9 / max [us], and each
class's share of the core's time."""
import argparse
import collections
import os
import re
import sys
import time

LINE = re.compile(r"^\s*(.+?)-(\d+)\s+\[(\d+)\]\s+\S+\s+([\d.]+): (\w+): (.*)$")
WAKING = re.compile(r"comm=(.*?) pid=(\d+) prio=(\d+) target_cpu=(\d+)")
SWITCH = re.compile(r"prev_comm=(.*?) prev_pid=(\d+) prev_prio=(\d+) prev_state=\S+ ==> next_comm=(.*?) next_pid=(\d+) next_prio=(\d+)")
TRACEFS = "/sys/kernel/tracing"
EVENTS = ["sched:sched_switch", "sched:sched_waking", "irq:softirq_entry", "irq:softirq_exit"]


def quantile(v, q):
    v = sorted(v)
    return v[min(len(v) - 1, int(q * len(v)))]


def analyse(lines, cpu=0):
    """{class: {"waits_us": [...], "share": fraction of the traced span, "worst": [(us, first, last line index)]}},
    a wait ending at the thread's switch-in or at its first event on the core, whichever comes first;
    the span [s], and the softirq share; a class is "comm/pPRIO" (the kernel's prio: 99 - SCHED_FIFO priority,
    120 the normal scheduler)."""
    want = f"{cpu:03d}"
    waking, waits, worst, run = {}, collections.defaultdict(list), collections.defaultdict(list), collections.Counter()
    first = last = last_switch = None
    soft = 0.0
    soft_start = None
    for i, line in enumerate(lines):
        m = LINE.match(line)
        if not m or m.group(3) != want:
            continue
        _, pid, _, t, event, rest = m.groups()
        t = float(t)
        first = t if first is None else first
        last = t
        if pid in waking and event != "sched_waking":  # it runs already (woken while still on the core, or switched in unseen)
            t0, i0, cls = waking.pop(pid)
            waits[cls].append((t - t0) * 1e6)
            worst[cls].append(((t - t0) * 1e6, i0, i))
        if event == "sched_waking":
            w = WAKING.search(rest)
            if w and w.group(4) == want:
                waking.setdefault(w.group(2), (t, i, f"{w.group(1)}/p{w.group(3)}"))
        elif event == "sched_switch":
            s = SWITCH.search(rest)
            if not s:
                continue
            if last_switch is not None:
                run[f"{s.group(1)}/p{s.group(3)}"] += t - last_switch
            last_switch = t
            if s.group(5) in waking:
                t0, i0, cls = waking.pop(s.group(5))
                waits[cls].append((t - t0) * 1e6)
                worst[cls].append(((t - t0) * 1e6, i0, i))
        elif event == "softirq_entry":
            soft_start = t
        elif event == "softirq_exit" and soft_start is not None:
            soft += t - soft_start
            soft_start = None
    span = (last - first) if first is not None else 0.0
    classes = {c: {"waits_us": v, "share": run.get(c, 0.0) / span if span else 0.0, "worst": sorted(worst[c])[-4:]}
               for c, v in waits.items()}
    return classes, span, (soft / span if span else 0.0)


def record(seconds, cpu, out):
    if not os.path.isdir(os.path.join(TRACEFS, "events")):
        os.system(f"mount -t tracefs nodev {TRACEFS} 2>/dev/null")
    if not os.path.isdir(os.path.join(TRACEFS, "events")):
        print(f"wake_latency: no tracefs at {TRACEFS} (root needed)", file=sys.stderr)
        return 2

    def put(name, text):
        with open(os.path.join(TRACEFS, name), "w") as f:
            f.write(text)
    try:
        put("tracing_on", "0")
        put("trace", "")
        put("buffer_size_kb", "65536")
        put("tracing_cpumask", format(1 << cpu, "x"))
        put("set_event", "\n".join(EVENTS) + "\n")
        put("tracing_on", "1")
        time.sleep(seconds)
        put("tracing_on", "0")
        with open(os.path.join(TRACEFS, "trace")) as f, open(out, "w") as g:
            g.write(f.read())
    finally:
        put("set_event", "")
        with open(os.path.join(TRACEFS, "tracing_cpumask"), "w") as f:
            f.write(format((1 << os.cpu_count()) - 1, "x"))
    print(f"wake_latency: {seconds:g} s of core {cpu} in {out}")
    return 0


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "record":
        ap = argparse.ArgumentParser(prog="wake_latency.py record")
        ap.add_argument("record")
        ap.add_argument("--seconds", type=float, default=6.0)
        ap.add_argument("--cpu", type=int, default=0)
        ap.add_argument("--out", required=True)
        a = ap.parse_args()
        if not 0.1 <= a.seconds <= 60:
            print("wake_latency: --seconds must be 0.1..60", file=sys.stderr)
            return 2
        return record(a.seconds, a.cpu, a.out)
    ap = argparse.ArgumentParser(prog="wake_latency.py", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("trace")
    ap.add_argument("--cpu", type=int, default=0)
    ap.add_argument("--worst", help="a class (e.g. recvUC/p17): its 4 longest waits, with what ran meanwhile")
    a = ap.parse_args()
    with open(a.trace, errors="replace") as f:
        lines = f.read().splitlines()
    classes, span, soft = analyse(lines, a.cpu)
    print(f"core {a.cpu}, {span:.2f} s traced, softirq {100 * soft:.2f} % of it")
    print(f"{'thread/prio':<24} {'wake-ups':>8} {'p50':>7} {'p99':>7} {'p99.9':>8} {'max [us]':>9} {'share':>7}")
    for cls, c in sorted(classes.items(), key=lambda kv: -len(kv[1]["waits_us"]))[:12]:
        v = c["waits_us"]
        print(f"{cls:<24} {len(v):>8} {quantile(v, .5):>7.1f} {quantile(v, .99):>7.1f} {quantile(v, .999):>8.1f} {max(v):>9.1f} "
              f"{100 * c['share']:>6.2f}%")
    if a.worst:
        want = f"[{a.cpu:03d}]"
        for us, i0, i1 in classes.get(a.worst, {"worst": []})["worst"]:
            held = collections.Counter(LINE.match(l).group(1) for l in lines[i0:i1 + 1] if want in l and LINE.match(l))
            print(f"--- {a.worst} waited {us:.0f} us; events on the core meanwhile by task: {dict(held.most_common(6))}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
