#!/usr/bin/env python3
"""Counts gaps in the sequence numbers of a `pivot tap export` folder: for each topic whose CSV
has a per-sample counter (seq, else sensor_seq), the samples missing between the first and the
last one recorded. Prints one line per topic; exits 1 if any sample is missing.
  check_recording_gaps.py CSV_DIR [--json OUT]"""
import csv
import json
import sys

# The counter that +1s per sample of each topic (docs/messages.md): the writer's own `seq`, or
# for the estimate and the reference the sensor sample they answer (one per tick).
# MpcDiagnostics (QP rate) and ServiceStatus (keyed heartbeats) have no such counter.
COUNTERS = {"SensorState": "seq", "GroundTruth": "seq", "RobotState": "sensor_seq", "GaitReference": "sensor_seq",
            "JointCommand": "seq"}


def main():
    folder = sys.argv[1]
    out = sys.argv[sys.argv.index("--json") + 1] if "--json" in sys.argv else None
    result, missing_total = {}, 0
    for topic, col in COUNTERS.items():
        try:
            f = open(f"{folder}/{topic}.csv")
        except OSError:
            continue
        with f:
            r = csv.DictReader(f)
            if col not in (r.fieldnames or []):
                print(f"{topic}: no '{col}' column")
                continue
            seqs = [int(row[col]) for row in r]
        if not seqs:
            continue
        seqs.sort()
        dup = len(seqs) - len(set(seqs))
        span = seqs[-1] - seqs[0] + 1
        missing = span - len(set(seqs))
        gaps = sum(1 for a, b in zip(seqs, seqs[1:]) if b - a > 1)
        missing_total += missing
        result[topic] = {"recorded": len(seqs), "first": seqs[0], "last": seqs[-1], "expected": span,
                         "missing": missing, "gaps": gaps, "duplicates": dup}
        print(f"{topic:16s} recorded {len(seqs):8d}  seq {seqs[0]}..{seqs[-1]}  expected {span:8d}  "
              f"missing {missing}  gaps {gaps}  duplicates {dup}")
    if out:
        with open(out, "w") as f:
            json.dump(result, f, indent=1)
    return 1 if missing_total else 0


if __name__ == "__main__":
    sys.exit(main())
