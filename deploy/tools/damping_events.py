#!/usr/bin/env python3
"""The plant's damping events, each judged: could a source have covered it?

The plant logs each entry into damping with the state of every JointCommand source at that
sample (pivot::CommandArbiter::owner_report and standby_report):

  commands stale for more than 0.02 s: damping at sample N (owner 'mpc' answered M (k behind); 'mpc-b' answered ...)
  the newest command is for the previous stance: damping ... (stance since sample S, owner 'mpc' answered M (k behind); ...)

An event is *uncovered* when no source could have driven the joints at that sample: every one
had stalled, failed, or was still proving itself after a restart (fewer than rejoin good and
agreeing answers in a row). One fault of one lane never does that while the other lane is up
and proven, so an uncovered event is a second fault: the live lane stalled too (on this machine,
a stall of its core) while the other was down or being repaired. An event a source could have
covered is a fault of the redundancy itself (arbitration, bridge, impact anticipation):
  * watchdog: a proven source (rejoin good and agreeing answers in a row, neither garbage nor
    degraded) was less than the command timeout behind;
  * stance switch: the owner answered one of the anticipation window's samples before the
    impact (its impact answer should have stood in; if the damping began only after the
    answer's anticipation ticks, plant.yaml impact_anticipation.ticks, it did stand in, and the
    event is covered only if a proven source had answered the new stance), or a proven standby did (bridge or
    anticipation).
A line without the owner's state (an older plant) is judged covered: it cannot be shown not to be.

5 ticks after a damping ended, the plant logs how long each sender's answers that came during
it (or in those ticks) had been in transit ("the last damping: ... in transit (...) up to: 'mpc'
26.6 ms, 'mpc-b' 0.1 ms"). A sender whose answers were held at least the command timeout had
computed them in time; the plant did not take them in: its one DDS receive thread was on a core
that stalled (an intake stall), or the network held them, or the sender stalled between computing
and sending. Such an event is named (`held`: those senders; `intake`: any); how it was judged
above stands.

Used by tests/stack/standby_fault_test.sh and partition_test.sh, and by fault_bench.py.
  damping_events.py PLANT_LOG [--timeout-samples 20] [--rejoin 20] [--anticipation 5]
prints one line per event and a count; exits 1 if any event was covered.
"""
import argparse
import re
import sys

_SOURCE = re.compile(r"'([^']+)' answered (\d+) \((\d+) behind(?:, ([a-z ()-]+?), (\d+) good and (\d+) agreeing in a row)?\)")


def sources(text):
    """[(name, seq, behind, health, good, agreeing)] in the order logged; the owner's health is None."""
    return [(m.group(1), int(m.group(2)), int(m.group(3)), m.group(4), int(m.group(5) or 0), int(m.group(6) or 0))
            for m in _SOURCE.finditer(text)]


def judge_line(line, timeout_samples=20, rejoin=20, anticipation=5, anticipation_ticks=10):
    """None if the line is no damping entry, else a dict: kind, sample or stance, owner, standbys,
    covered (bool) and why (words)."""
    watchdog = "commands stale for more than" in line
    stance = "for the previous stance: damping" in line
    if not watchdog and not stance:
        return None
    event = {"time": line[:23], "kind": "watchdog" if watchdog else "stance", "line": line.rstrip()}
    owner_m = re.search(r"owner ('[^']+' answered \d+ \(\d+ behind\)|no owner)", line)
    if not owner_m:
        event.update(covered=True, why="the line has no owner state (an older plant): not shown to be uncovered")
        return event
    owner = sources(owner_m.group(1))
    rest = line[owner_m.end():]
    standbys = sources(rest)
    event["owner"], event["standbys"] = (owner[0] if owner else None), standbys

    def proven(s):
        return s[3] not in ("garbage", "degraded") and s[4] >= rejoin and s[5] >= rejoin

    if watchdog:
        on_time = [s for s in standbys if s[2] < timeout_samples and proven(s)]
        if on_time:
            event.update(covered=True, why=f"'{on_time[0][0]}' was proven and {on_time[0][2]} samples behind")
        else:
            detail = ", ".join(f"'{s[0]}' {s[2]} behind, {s[3]}, {s[4]} good, {s[5]} agreeing" for s in standbys)
            event.update(covered=False, why="no proven source within the command timeout: " + (detail or "no standby"))
        return event
    first = int(re.search(r"stance since sample (\d+)", line).group(1))
    window = first - anticipation
    entry = owner[0][1] + owner[0][2] if owner else None  # the sample the damping began at
    if owner and owner[0][1] >= window and entry - first >= anticipation_ticks:
        # The impact answer stood in for all the ticks it may (plant.yaml impact_anticipation.ticks);
        # the damping began after them: covered only if a proven source had answered the new stance.
        fresh = [s for s in standbys if s[1] >= first and proven(s)]
        if fresh:
            event.update(covered=True, why=f"the proven standby '{fresh[0][0]}' answered the new stance (sample {fresh[0][1]})")
        else:
            event.update(covered=False, why=f"the owner's impact answer drove its {anticipation_ticks} ticks from sample {first}; "
                         "no source answered the new stance within them (every source stalled)")
        return event
    if owner and owner[0][1] >= window:
        event.update(covered=True, why=f"the owner '{owner[0][0]}' answered sample {owner[0][1]}, {first - owner[0][1]} before the impact: "
                     "its impact answer should have stood in")
        return event
    bridge = [s for s in standbys if s[1] >= window and s[3] not in ("garbage", "degraded") and s[4] >= rejoin]
    if bridge:
        event.update(covered=True, why=f"the proven standby '{bridge[0][0]}' answered sample {bridge[0][1]} (the stance began at {first})")
    else:
        event.update(covered=False, why=f"no source answered any of the {anticipation} samples before the impact at {first} "
                     f"(owner at {owner[0][1] if owner else '-'}" + "".join(f", '{s[0]}' at {s[1]}" for s in standbys) + ")")
    return event


_TRANSIT_LINE = re.compile(r"the last damping: the answers that arrived during it .* up to: (.*)$")
_TRANSIT = re.compile(r"'([^']+)' ([0-9.]+) ms")


def events(plant_log, timeout_samples=20, **kw):
    """The damping events of a plant log, each judged (judge_line), with the transit of the
    answers that came during it (`transit_ms`: {sender: ms}, None if not logged), `held` (the
    senders held the command timeout or longer) and `intake` (any)."""
    out = []
    for line in open(plant_log, errors="replace"):
        e = judge_line(line, timeout_samples=timeout_samples, **kw)
        if e:
            e.update(transit_ms=None, held=[], intake=False)
            out.append(e)
        elif out and out[-1]["transit_ms"] is None and "the last damping: the answers" in line:
            m = _TRANSIT_LINE.search(line)
            if not m:
                continue
            last = out[-1]
            last["transit_ms"] = {name: float(ms) for name, ms in _TRANSIT.findall(m.group(1))}
            last["held"] = sorted(n for n, ms in last["transit_ms"].items() if ms >= timeout_samples)  # 1 ms samples
            if last["held"]:
                last["intake"] = True  # named, never excused: a covered event stays covered
                last["why"] += "; computed in time and held in transit: " + ", ".join(
                    f"'{n}' {last['transit_ms'][n]:.1f} ms" for n in last["held"]) + " (the plant's intake stalled, or the network)"
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("plant_log")
    ap.add_argument("--timeout-samples", type=int, default=20)
    ap.add_argument("--rejoin", type=int, default=20)
    ap.add_argument("--anticipation", type=int, default=5)
    a = ap.parse_args()
    evs = events(a.plant_log, timeout_samples=a.timeout_samples, rejoin=a.rejoin, anticipation=a.anticipation)
    for e in evs:
        print(f"{e['time'][11:]} {e['kind']} damping, {'COVERED' if e['covered'] else 'uncovered'}: {e['why']}")
    covered = sum(e["covered"] for e in evs)
    intake = sum(e["intake"] for e in evs)
    print(f"damping events: {len(evs)} ({covered} a source could have covered, {len(evs) - covered} with every source stalled or failed, "
          f"{intake} of them an intake stall)")
    return 1 if covered else 0


if __name__ == "__main__":
    sys.exit(main())
