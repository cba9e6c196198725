#!/usr/bin/env python3
"""The topic graph is declared once, in deploy/launch/topics.yaml (the DDS Security
permissions are signed from it). docs/architecture.md's process table must say the same:
for every process of the table, its `reads` and `writes` equal the identity's subscribe and
publish lists (topics; the partitions of "Topic@partition" entries are docs/security.md's).
Fails listing every difference."""
import os
import re
import sys

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def main():
    with open(os.path.join(ROOT, "deploy", "launch", "topics.yaml")) as f:
        graph = yaml.safe_load(f)["identities"]
    rows = {}
    with open(os.path.join(ROOT, "docs", "architecture.md")) as f:
        for line in f:
            m = re.match(r"^\| `pivot_(\w+)`[^|]*\|[^|]*\|([^|]*)\|([^|]*)\|", line)
            if m:
                split = lambda cell: {t.strip() for t in cell.split(",") if t.strip() and t.strip() not in ("–", "files")}
                rows[m.group(1)] = (split(m.group(2)), split(m.group(3)))
    problems = []
    if not rows:
        problems.append("docs/architecture.md: no process table found")
    for proc, (reads, writes) in rows.items():
        if proc not in graph:
            problems.append(f"pivot_{proc}: in docs/architecture.md but no identity '{proc}' in deploy/launch/topics.yaml")
            continue
        topics = lambda entries: {e.split("@")[0] for e in entries or []}  # "JointCommand@primary": the topic
        pub, sub = topics(graph[proc].get("publish")), topics(graph[proc].get("subscribe"))
        if reads != sub:
            problems.append(f"pivot_{proc} reads: docs say {sorted(reads)}, topics.yaml subscribes {sorted(sub)}")
        if writes != pub:
            problems.append(f"pivot_{proc} writes: docs say {sorted(writes)}, topics.yaml publishes {sorted(pub)}")
    for p in problems:
        print(p)
    print(f"{len(rows)} processes compared, {len(problems)} differences")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
