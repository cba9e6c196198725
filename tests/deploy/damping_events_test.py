#!/usr/bin/env python3
"""deploy/tools/damping_events.py, case by case: which damping entries a source could have
covered (a fault of the redundancy: the fault tests fail) and which had every source stalled or
failed (a second fault: counted). Plant log lines as pivot::PlantStage writes them."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "deploy", "tools"))
import damping_events  # noqa: E402

P = "2026-12-18T12:07:15.599Z plant WARN "
WATCHDOG = P + "commands stale for more than 0.02 s: damping at sample {n} (owner {owner}; {standbys})"
STANCE = P + ("the newest command is for the previous stance: damping until one for the new stance arrives "
              "(stance since sample {first}, owner {owner}; {standbys})")


def judged(line):
    e = damping_events.judge_line(line)
    assert e is not None, line
    return e


cases = [
    # watchdog: the standby stalled too (30 behind) -> uncovered
    (WATCHDOG.format(n=100, owner="'mpc' answered 78 (22 behind)",
                     standbys="'mpc-b' answered 70 (30 behind, late, 500 good and 400 agreeing in a row)"), False),
    # watchdog: a proven standby 5 behind was there -> covered (the arbiter should have switched)
    (WATCHDOG.format(n=200, owner="'mpc' answered 178 (22 behind)",
                     standbys="'mpc-b' answered 195 (5 behind, late, 500 good and 400 agreeing in a row)"), True),
    # watchdog: an on-time standby still proving itself after a restart -> uncovered
    (WATCHDOG.format(n=300, owner="'mpc' answered 278 (22 behind)",
                     standbys="'mpc-b' answered 299 (1 behind, healthy, 5 good and 0 agreeing in a row)"), False),
    # watchdog: a garbage standby on time -> uncovered (it failed too)
    (WATCHDOG.format(n=300, owner="'mpc' answered 278 (22 behind)",
                     standbys="'mpc-b' answered 299 (1 behind, garbage, 50 good and 50 agreeing in a row)"), False),
    # watchdog: no standby at all -> uncovered
    (WATCHDOG.format(n=300, owner="'mpc' answered 278 (22 behind)", standbys="no standby"), False),
    # stance: the owner answered 2 before the impact: its impact answer should have stood in -> covered
    (STANCE.format(first=400, owner="'mpc' answered 398 (2 behind)",
                   standbys="'mpc-b' answered 380 (20 behind, late, 0 good and 0 agreeing in a row)"), True),
    # stance: a proven standby answered the new stance (a bridge) -> covered
    (STANCE.format(first=400, owner="'mpc' answered 390 (10 behind)",
                   standbys="'mpc-b' answered 400 (0 behind, healthy, 300 good and 0 agreeing in a row)"), True),
    # stance: nobody answered any of the 5 samples before the impact -> uncovered
    (STANCE.format(first=500, owner="'mpc' answered 490 (10 behind)", standbys="no standby"), False),
    # an older plant's line without the owner's state: not shown to be uncovered -> covered
    (P + "commands stale for more than 0.02 s: damping (no standby)", True),
]
for line, covered in cases:
    e = judged(line)
    print(f"{'covered  ' if e['covered'] else 'uncovered'} {e['kind']:<8} {e['why']}")
    assert e["covered"] == covered, f"expected covered={covered}: {line}"
assert damping_events.judge_line(P + "command source switched from 'mpc' (late) to 'mpc-b'") is None, "not a damping entry"
print(f"damping_events: {len(cases)} cases as expected")
