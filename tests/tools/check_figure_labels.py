#!/usr/bin/env python3
"""Every figure in the docs says which plant and contact produced it: the alt text of each
image names one of the plants with its contact in parentheses, e.g.
`![push envelope (ODE, pinned)](figures/push_envelope.png)`. Plants: ODE (pinned or frictional),
MuJoCo (frictional), the model plant (pinned), or `no plant` for a figure that shows none.
Fails listing every image whose alt text does not."""
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
IMAGE = re.compile(r"!\[([^\]]*)\]\(([^)]+)\)")
LABEL = re.compile(r"\((ODE, (pinned|frictional)|MuJoCo, frictional|model plant, pinned|no plant)[^)]*\)")


def main():
    bad, seen = [], 0
    paths = [os.path.join(ROOT, "README.md")] + [os.path.join(ROOT, "docs", f) for f in sorted(os.listdir(os.path.join(ROOT, "docs")))]
    for path in paths:
        if not path.endswith(".md"):
            continue
        with open(path) as f:
            for n, line in enumerate(f, 1):
                for m in IMAGE.finditer(line):
                    seen += 1
                    if not LABEL.search(m.group(1)):
                        bad.append(f"{os.path.relpath(path, ROOT)}:{n}: ![{m.group(1)}]({m.group(2)}) names no plant and contact")
    for b in bad:
        print(b)
    print(f"{seen} figures, {len(bad)} without a plant and contact label")
    return 1 if bad or seen == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
