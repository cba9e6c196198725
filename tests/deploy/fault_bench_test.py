#!/usr/bin/env python3
"""deploy/tools/fault_bench.py's reading of the plant's switch lines, case by case: every cause
(one holds parentheses of its own), the proof counts, the torque jump or none at an impact, and the lanes' difference at their last common sample (logged since
2026-12-24, None before).
Until 2026-12-24 a switch back to the primary (outranked) was not read, so the bench took lane b
for the owner after it, and no torque jump was read once the proof counts came before it."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "deploy", "tools"))
import fault_bench  # noqa: E402

P = "2026-12-24T12:43:17.252Z plant WARN command source switched from "
cases = [
    (P + "'mpc-b' (outranked (a higher-ranked source is back)) to 'mpc' 0 ms after the last good command of 'mpc-b' "
         "(0 samples; 'mpc' proven for 0 answers), torque jump 0.387822 N m",
     {"from": "mpc-b", "cause": "outranked (a higher-ranked source is back)", "to": "mpc", "gap_ms": 0.0, "jump_nm": 0.387822, "lanes_nm": None}),
    (P + "'mpc' (late) to 'mpc-b' 7.97521 ms after the last good command of 'mpc' (3 samples; 'mpc-b' proven for 1422 answers), "
         "torque jump 1.8707 N m",
     {"from": "mpc", "cause": "late", "to": "mpc-b", "gap_ms": 7.97521, "jump_nm": 1.8707, "lanes_nm": None}),
    (P + "'mpc' (late) to 'mpc-b' 21.1 ms after the last good command of 'mpc' (20 samples; 'mpc-b' proven for 3994 answers; "
         "every proven standby as far behind for 17 of those samples), torque jump 159.4 N m",
     {"from": "mpc", "cause": "late", "to": "mpc-b", "gap_ms": 21.1, "jump_nm": 159.4, "lanes_nm": None}),
    (P + "'mpc-b' (previous stance) to 'mpc' 2.5 ms after the last good command of 'mpc-b' (3 samples; 'mpc' proven for 9 answers), "
         "at an impact",
     {"from": "mpc-b", "cause": "previous stance", "to": "mpc", "gap_ms": 2.5, "jump_nm": None, "lanes_nm": None}),
    (P + "'mpc' (late) to 'mpc-b' 4.1 ms after the last good command of 'mpc' (4 samples; 'mpc-b' proven for 812 answers), "
         "torque jump 36.2 N m, the lanes 0.0125 N m apart at the last sample both answered",
     {"from": "mpc", "cause": "late", "to": "mpc-b", "gap_ms": 4.1, "jump_nm": 36.2, "lanes_nm": 0.0125}),
    (P + "'mpc-b' (previous stance) to 'mpc' 2.5 ms after the last good command of 'mpc-b' (3 samples; 'mpc' proven for 9 answers), "
         "at an impact, no sample both answered",
     {"from": "mpc-b", "cause": "previous stance", "to": "mpc", "gap_ms": 2.5, "jump_nm": None, "lanes_nm": None}),
    (P + "'mpc' (garbage) to 'mpc-b' 1.2 ms after the last good command of 'mpc' (1 samples), torque jump 14 N m\n",
     {"from": "mpc", "cause": "garbage", "to": "mpc-b", "gap_ms": 1.2, "jump_nm": 14.0, "lanes_nm": None}),
]
bad = 0
for line, want in cases:
    got = fault_bench.switch_line(line)
    if got != want:
        bad += 1
        print(f"FAIL: {line!r}\n  got  {got}\n  want {want}")
if fault_bench.switch_line("2026-12-24T12:43:16.731Z plant INFO command source: 'mpc-b' drives the joints") is not None:
    bad += 1
    print("FAIL: the first owner's line read as a switch")
print(f"{len(cases) + 1 - bad} of {len(cases) + 1} cases as expected")
sys.exit(1 if bad else 0)
