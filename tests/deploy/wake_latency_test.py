#!/usr/bin/env python3
"""deploy/tools/wake_latency.py's reading of an ftrace, on a hand-made trace: a wake-up's wait
ends at the switch to that thread on the traced core (or at its own first event there: woken while
it still ran), a wake-up aimed at another core or traced
on another core is not counted, the threads are told apart by name and priority, and each
class's share of the core is the time from its switch-in to the next switch."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "deploy", "tools"))
import wake_latency  # noqa: E402

TRACE = """# tracer: nop
 pivot_plant-10 [000] d.s4. 100.000000: sched_waking: comm=recvUC pid=20 prio=17 target_cpu=000
 pivot_plant-10 [000] d.s4. 100.000001: sched_waking: comm=recvUC pid=30 prio=120 target_cpu=001
 pivot_plant-10 [000] d..2. 100.000010: sched_switch: prev_comm=pivot_plant prev_pid=10 prev_prio=11 prev_state=S ==> next_comm=tev next_pid=40 next_prio=15
 pivot_plant-10 [000] ..s1. 100.000012: softirq_entry: vec=3 [action=NET_RX]
 pivot_plant-10 [000] ..s1. 100.000014: softirq_exit: vec=3 [action=NET_RX]
 tev-40 [000] d..2. 100.000110: sched_switch: prev_comm=tev prev_pid=40 prev_prio=15 prev_state=S ==> next_comm=recvUC next_pid=20 next_prio=17
 other-50 [001] d..2. 100.000120: sched_waking: comm=recvUC pid=20 prio=17 target_cpu=000
 recvUC-20 [000] d..2. 100.000200: sched_switch: prev_comm=recvUC prev_pid=20 prev_prio=17 prev_state=S ==> next_comm=swapper/0 next_pid=0 next_prio=120
 swapper-0 [000] d.h2. 100.000300: sched_waking: comm=recvUC pid=21 prio=49 target_cpu=000
 swapper-0 [000] d..2. 100.000303: sched_switch: prev_comm=swapper/0 prev_pid=0 prev_prio=120 prev_state=R ==> next_comm=recvUC next_pid=21 next_prio=49
 recvUC-21 [000] d.s4. 100.000500: sched_waking: comm=recvUC pid=21 prio=49 target_cpu=000
 recvUC-21 [000] ..s1. 100.000502: softirq_entry: vec=3 [action=NET_RX]
 recvUC-21 [000] ..s1. 100.000503: softirq_exit: vec=3 [action=NET_RX]
 recvUC-21 [000] d..2. 100.001000: sched_switch: prev_comm=recvUC prev_pid=21 prev_prio=49 prev_state=S ==> next_comm=swapper/0 next_pid=0 next_prio=120
"""
classes, span, soft = wake_latency.analyse(TRACE.splitlines(), cpu=0)
bad = []
want = {"recvUC/p17": [110.0], "recvUC/p49": [3.0, 2.0]}  # the second: woken while it ran, its own event 2 us later
got = {c: [round(w, 3) for w in v["waits_us"]] for c, v in classes.items()}
if got != want:
    bad.append(f"waits {got}, want {want} (the one aimed at core 1 and the one traced on core 1 left out)")
if abs(span - 0.001) > 1e-9:
    bad.append(f"span {span}, want 0.001 s")
if abs(soft - 0.003) > 1e-9:
    bad.append(f"softirq share {soft}, want 0.003")
share = classes.get("recvUC/p17", {}).get("share", 0)
if abs(share - 0.090) > 1e-9:  # 100.000110 -> 100.000200 of 1 ms
    bad.append(f"recvUC/p17's share {share}, want 0.090")
if classes.get("recvUC/p49", {}).get("worst", [(0, 0, 0)])[-1][1:]  != (9, 10):
    bad.append(f"recvUC/p49's worst wait lines {classes.get('recvUC/p49', {}).get('worst')}, want lines 9..10 (the header is line 0)")
for b in bad:
    print("FAIL:", b)
print(f"wake latency: {'as expected' if not bad else f'{len(bad)} failures'}")
sys.exit(1 if bad else 0)
