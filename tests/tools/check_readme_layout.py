#!/usr/bin/python3
"""The README's layout names every folder: each top-level folder of common/, services/ and
tools/ appears in README.md's "## Layout" block (as "name/" or "name"), and every folder the
block names under them exists. Fails listing each difference."""
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def main():
    text = open(os.path.join(ROOT, "README.md")).read()
    m = re.search(r"## Layout\n\n```\n(.*?)```", text, re.S)
    if not m:
        print("README.md has no '## Layout' block")
        return 1
    block = m.group(1)
    problems = []
    for top in ("common", "services", "tools"):
        if not re.search(rf"^{top}/", block, re.M):
            problems.append(f"{top}/ is not in the layout")
        for d in sorted(os.listdir(os.path.join(ROOT, top))):
            if not os.path.isdir(os.path.join(ROOT, top, d)):
                continue
            if not re.search(rf"(^|[\s,(]){re.escape(d)}/?([\s,)]|$)", block, re.M):
                problems.append(f"{top}/{d} is not named in README.md's layout")
    for line in block.splitlines():  # "  name/   ..." lines under common/ and tools/ must exist
        m2 = re.match(r"^  ([a-z_]+)/\s", line)
        if m2 and not any(os.path.isdir(os.path.join(ROOT, t, m2.group(1))) for t in ("common", "services", "tools")):
            problems.append(f"README.md's layout names {m2.group(1)}/, which does not exist")
    # Tests mirror the layout (DEVELOPERS.md, "Where things go"): every test source is in a
    # folder named for a folder of common/, services/ or tools/, or one of the stack-wide ones.
    stack_wide = {"deploy", "supervisor", "stack", "tools", "fuzz", "config", "data", "external"}
    tree = {d for t in ("common", "services", "tools") for d in os.listdir(os.path.join(ROOT, t))
            if os.path.isdir(os.path.join(ROOT, t, d))}
    tests = os.path.join(ROOT, "tests")
    for f in sorted(os.listdir(tests)):
        if f.endswith(("_test.cpp", "_test.sh", "_test.py")):
            problems.append(f"tests/{f} is not in a folder that mirrors the tree (tests/<lib or program>/)")
        elif os.path.isdir(os.path.join(tests, f)) and f not in tree | stack_wide and not f.startswith("__"):
            problems.append(f"tests/{f}/ names no folder of common/, services/ or tools/ (nor a stack-wide one)")
    for p in problems:
        print(p)
    print(f"{len(problems)} differences")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
