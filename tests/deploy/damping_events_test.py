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
    # stance: the owner's impact answer drove its 10 ticks (the damping began 10 after the stance,
    # CI 2026-12-24) and both lanes were still 12 behind -> uncovered (every source stalled)
    (STANCE.format(first=60666, owner="'mpc-b' answered 60664 (12 behind)",
                   standbys="'mpc' answered 60664 (12 behind, late, 484 good and 473 agreeing in a row)"), False),
    # stance: the same, but a proven standby had answered the new stance -> covered
    (STANCE.format(first=60666, owner="'mpc-b' answered 60664 (12 behind)",
                   standbys="'mpc' answered 60667 (9 behind, late, 484 good and 473 agreeing in a row)"), True),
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

# events(): the end of each damping says which senders' answers were held in transit the 20 ms
# timeout or longer (computed in time, taken in late: the plant's intake stalled, or the network).
import tempfile  # noqa: E402
FRESH = P.replace("WARN", "INFO") + ("the last damping: the answers that arrived during it and the 5 ticks after it had been in "
                                     "transit (their sender's stamp to the plant) up to: {ms}")
log = "\n".join([
    WATCHDOG.format(n=100, owner="'mpc' answered 79 (21 behind)", standbys="'mpc-b' answered 79 (21 behind, late, 500 good and 400 agreeing in a row)"),
    P + "command source switched from 'mpc' (late) to 'mpc-b' 24.5 ms after the last good command of 'mpc' (23 samples)",
    FRESH.format(ms="'mpc' 25.2 ms, 'mpc-b' 24.100000 ms"),
    WATCHDOG.format(n=900, owner="'mpc' answered 879 (21 behind)", standbys="'mpc-b' answered 860 (40 behind, late, 500 good and 400 agreeing in a row)"),
    FRESH.format(ms="'mpc' 25.2 ms, 'mpc-b' 0.3 ms"),
    FRESH.format(ms="'mpc' 30 ms, 'mpc-b' 30 ms"),  # a later end without a damping before it belongs to none
    WATCHDOG.format(n=2000, owner="'mpc' answered 1978 (22 behind)", standbys="'mpc-b' answered 1995 (5 behind, late, 500 good and 400 agreeing in a row)"),
    FRESH.format(ms="'mpc' 26 ms, 'mpc-b' 27 ms"),
    WATCHDOG.format(n=3000, owner="'mpc' answered 2979 (21 behind)", standbys="no standby"),
    FRESH.format(ms="'mpc' 26 ms"),  # one sender: its own core or the intake, not told apart
]) + "\n"
with tempfile.NamedTemporaryFile("w", suffix=".log", delete=False) as f:
    f.write(log)
evs = damping_events.events(f.name)
os.unlink(f.name)
assert [e["transit_ms"] for e in evs] == [{"mpc": 25.2, "mpc-b": 24.1}, {"mpc": 25.2, "mpc-b": 0.3}, {"mpc": 26, "mpc-b": 27},
                                          {"mpc": 26}], evs
assert [e["held"] for e in evs] == [["mpc", "mpc-b"], ["mpc"], ["mpc", "mpc-b"], ["mpc"]], evs
assert [e["covered"] for e in evs] == [False, False, True, False], "an intake stall is named, never excused: a covered event stays covered"
assert "held in transit: 'mpc' 25.2 ms, 'mpc-b' 24.1 ms" in evs[0]["why"] and "'mpc-b' 0.3" not in evs[1]["why"]
FRESH_FAST = FRESH.format(ms="'mpc' 0.2 ms, 'mpc-b' 0.3 ms")
with tempfile.NamedTemporaryFile("w", suffix=".log", delete=False) as f:
    f.write(WATCHDOG.format(n=100, owner="'mpc' answered 79 (21 behind)", standbys="no standby") + "\n" + FRESH_FAST + "\n")
evs = damping_events.events(f.name)
os.unlink(f.name)
assert not evs[0]["intake"] and "transit" not in evs[0]["why"], "answers that arrived at once: the senders were late, nothing held"
print(f"damping_events: {len(cases)} cases and 5 damping ends as expected")
