#!/usr/bin/env python3
"""deploy/tools/fault_bench.py's latency figure, the walks replaced by a stand-in: the pairs of
walks without and with the standby lane alternate their order round by round (the shared
machine's load drifts over minutes), and each figure is the median over the rounds, every
round's own kept beside it. Until 2026-12-24 it was one walk of each, back to back."""
import argparse
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "deploy", "tools"))
import fault_bench  # noqa: E402

calls = []
# (p50, p99) of each walk in the order it runs: without, with | with, without | without, with
figures = iter([(200, 400), (230, 460), (260, 500), (210, 390), (220, 410), (215, 420)])


def fake_run_stack(out, domain, clock, seconds, env, keys, up_args=()):
    calls.append(("with" if "--standby" in up_args else "without", os.path.basename(out)))
    p50, p99 = next(figures)
    return {"hops_us": {"end_to_end": {"p50": p50, "p99": p99, "max": p99 * 2, "count": 1000},
                        "plant_to_estimator": {"p50": p50 / 3}},
            "deadline_misses": 1, "late_command_ticks": 2, "damping_ticks": 0}


fault_bench.run_stack = fake_run_stack
a = argparse.Namespace(latency_rounds=3, latency_seconds=30, out="/nonexistent", domain=0)
lat = fault_bench.latency_rounds(a, {}, None)
bad = []
want_order = ["without", "with", "with", "without", "without", "with"]
if [c[0] for c in calls] != want_order:
    bad.append(f"order {[c[0] for c in calls]}, want {want_order}")
if len({c[1] for c in calls}) != 6:
    bad.append(f"the walks share a folder: {[c[1] for c in calls]}")
w, s = lat["without standby"], lat["with standby"]
# without: (200,400), (210,390), (220,410); with: (230,460), (260,500), (215,420)
if (w["end_to_end_us"]["p50"], w["end_to_end_us"]["p99"]) != (210, 400):
    bad.append(f"without: {w['end_to_end_us']}, want the medians 210 / 400")
if (s["end_to_end_us"]["p50"], s["end_to_end_us"]["p99"]) != (230, 460):
    bad.append(f"with: {s['end_to_end_us']}, want the medians 230 / 460")
if [r["p50"] for r in s["rounds"]] != [230, 260, 215]:
    bad.append(f"with: rounds {s['rounds']}")
if w["deadline_misses"] != 3 or w["minutes"] != 1.5:
    bad.append(f"without: {w['deadline_misses']} misses in {w['minutes']} min, want 3 in 1.5")
# --latency-only: the same figures into standby_cost.json, with the machine's floor beside them.
import json  # noqa: E402
import tempfile  # noqa: E402
with tempfile.TemporaryDirectory() as d:
    fault_bench.report_cost(lat, {"timer_late_us_p99": 42.0}, d)
    with open(os.path.join(d, "standby_cost.json")) as f:
        cost = json.load(f)
    if cost["latency"]["with standby"]["end_to_end_us"]["p99"] != 460 or cost["machine_floor"]["timer_late_us_p99"] != 42.0:
        bad.append(f"standby_cost.json: {cost}")
for b in bad:
    print("FAIL:", b)
print(f"latency rounds: {'as expected' if not bad else f'{len(bad)} failures'}")
sys.exit(1 if bad else 0)
