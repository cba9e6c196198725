"""The sensor->command latency histogram of one or more runs (pivot_monitor's
latency_histogram.csv), and their per-hop table: used by pivot bench and pivot plot."""
import csv
import os

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_histogram(path):
    with open(path) as f:
        return [(float(r["lower_us"]), float(r["upper_us"]), int(r["count"])) for r in csv.DictReader(f)]


def draw(runs, out_png, title="sensor -> command latency (end to end)"):
    """runs: list of (label, run folder holding latency_histogram.csv[, colour]). Left: the
    histogram; right: the fraction of commands later than x (log-log), where p99 is the crossing
    of 1 %. A run's colour is its own (pivot bench gives each lever one for every figure), else
    the n-th of the list, whether or not an earlier run had a histogram."""
    fig, (ax, tail) = plt.subplots(1, 2, figsize=(11, 4.2), dpi=110)
    for n, run in enumerate(runs):
        label, folder = run[0], run[1]
        colour = run[2] if len(run) > 2 else f"C{n % 10}"
        path = os.path.join(folder, "latency_histogram.csv")
        if not os.path.exists(path):
            continue
        bins = read_histogram(path)
        total = sum(n for _, _, n in bins) or 1
        # the bins are logarithmic (1 % wide): merged 10 by 10 for the histogram
        xs, ys = [], []
        for i in range(0, len(bins), 10):
            chunk = bins[i:i + 10]
            xs.append((chunk[0][0] * chunk[-1][1]) ** 0.5)
            ys.append(sum(n for _, _, n in chunk) / total)
        line, = ax.step(xs, ys, where="mid", label=label, color=colour)
        later, cx, cy = total, [], []
        for lo, hi, n in bins:
            later -= n
            if later > 0:
                cx.append(hi)
                cy.append(later / total)
        tail.step(cx, cy, where="post", color=line.get_color(), label=label)
    ax.set_xscale("log")
    ax.set_xlabel("latency [µs] (log scale)")
    ax.set_ylabel("fraction of commands")
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="upper right")
    tail.set_xscale("log")
    tail.set_yscale("log")
    tail.axhline(0.01, color="gray", linestyle=":", linewidth=1)
    tail.text(tail.get_xlim()[0], 0.01, " p99", color="gray", va="bottom", fontsize=8)
    tail.axvline(300, color="gray", linestyle="--", linewidth=1)
    tail.text(300, tail.get_ylim()[0], " 300 µs (the goal's p99)", color="gray", va="bottom", fontsize=8)
    tail.set_xlabel("latency [µs] (log scale)")
    tail.set_ylabel("fraction of commands later than this")
    tail.set_title("the tail")
    tail.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(out_png)
    plt.close(fig)
    return out_png
