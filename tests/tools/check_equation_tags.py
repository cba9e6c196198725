#!/usr/bin/env python3
"""Every reference to an equation of the paper (Powell & Ames) in code comments and docs uses
one tag form, `[PA eq. N]`, one tag per equation and no ranges, so that `grep -rn "PA eq. 28"`
finds every place that implements or discusses (28). Fails listing any other form found."""
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DIRS = ["common", "services", "tools", "deploy", "docs", "idl", "tests", "README.md"]
BAD = [
    (re.compile(r"\b[Ee]qs?\.\s*\(\d"), "eq. (N)"),
    (re.compile(r"\b[Ee]qs\.\s*\d"), "eqs. N"),
    (re.compile(r"(?<!\[PA )\b[Ee]q\.\s*\d"), "eq. N without [PA ...]"),
    (re.compile(r"\b[Ee]quations?\s*\(?\d"), "equation N"),
    (re.compile(r"\(\d{1,2}\)\s*[-–]\s*\(\d{1,2}\)"), "a range (N)-(M)"),
    (re.compile(r"\[PA eq\. \d+\s*[-–,]"), "a range or list inside one tag"),
    # A bare equation number: "(24)" ending a comment, or before ":" or " in" ("(20): x_s- = ...").
    (re.compile(r"(^|\s)\([1-9]\d?\)(?=\s*$|:|\s+in\s)"), "a bare (N)"),
]


def prose(path, text):
    """The parts of a file that are prose: comments in code, text outside code in Markdown."""
    if path.endswith(".md"):
        out, code = [], False
        for line in text.split("\n"):
            if line.strip().startswith("```"):
                code = not code
                out.append("")
                continue
            out.append("" if code else re.sub(r"`[^`]*`", "", line))
        return out
    if path.endswith((".cpp", ".hpp", ".idl")):
        return [line[line.find("//"):] if "//" in line else "" for line in text.split("\n")]
    if path.endswith((".py", ".yaml", ".sh")):
        return [line[line.find("#"):] if "#" in line else "" for line in text.split("\n")]
    return []


def main():
    found = []
    for d in DIRS:
        top = os.path.join(ROOT, d)
        files = [top] if os.path.isfile(top) else [os.path.join(r, f) for r, _, fs in os.walk(top) for f in fs]
        for f in files:
            if "node_modules" in f or "/corpus/" in f or f.endswith("check_equation_tags.py"):
                continue
            try:
                text = open(f, encoding="utf-8").read()
            except (UnicodeDecodeError, OSError):
                continue
            for i, line in enumerate(prose(f, text)):
                for rx, what in BAD:
                    if rx.search(line):
                        found.append(f"{os.path.relpath(f, ROOT)}:{i + 1}: {what}: {line.strip()[:120]}")
    for f in found:
        print(f)
    print(f"{len(found)} equation references not in the [PA eq. N] form")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
