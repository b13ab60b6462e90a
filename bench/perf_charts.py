#!/usr/bin/env python3
"""Charts of the performance benchmarks (docs/performance.md).

Reads Google Benchmark JSON files (``--benchmark_out=FILE --benchmark_out_format=json``) of
step_bench and lcp_bench and draws, into docs/figures/ (or --out):

- perf_steps.png: time per step (ns, log scale) of every stepper, grouped by scene and regime
  (step_bench's ``step/<method>/<scene>/<regime>`` runs);
- perf_bead_scaling.png: time per step of the bead column against the number of beads N,
  log–log, at rest (BM_bead_rest) and over the landing (BM_bead_landing), with the
  least-squares slope of log(time) against log N in the legend.

With repetitions (``--benchmark_repetitions=5 --benchmark_report_aggregates_only=true``) the
medians are used; without, the single runs. ``--table`` also prints the time per step of every
step_bench stepper and scene as a Markdown table (the one in docs/performance.md): with several
step_bench files, each cell is the range of their medians (the charts take the last file's median).

    python3 bench/perf_charts.py step.json lcp.json [--out docs/figures] [--table]
"""

import argparse
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load_runs(paths):
    """{run_name: benchmark entry}, medians preferred over single iterations."""
    runs, medians = {}, {}
    for path in paths:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
        for b in data.get("benchmarks", []):
            if b.get("error_occurred"):
                continue
            name = b.get("run_name", b["name"])
            if b.get("run_type") == "aggregate":
                if b.get("aggregate_name") == "median":
                    medians[name] = b
            else:
                runs.setdefault(name, b)
    runs.update(medians)
    return runs


def seconds_per_step(b):
    """The benchmark's time per step in seconds: its time_per_step counter, else cpu_time (one
    step per iteration). Both are CPU time (rate counters divide by CPU time), so runs on a
    shared machine stay comparable."""
    if "time_per_step" in b:
        return float(b["time_per_step"])
    scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b.get("time_unit", "ns")]
    return float(b["cpu_time"]) * scale


def slope(xs, ys):
    lx = [math.log(x) for x in xs]
    ly = [math.log(y) for y in ys]
    mx, my = sum(lx) / len(lx), sum(ly) / len(ly)
    sxx = sum((a - mx) ** 2 for a in lx)
    return sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / sxx if sxx > 0 else float("nan")


def step_cells(runs):
    """The step/<method>/<scene>/<regime> runs: ({(scene, regime): {method: ns}}, methods in
    the order met, (scene, regime) groups sorted by scene then free flight, impact, contact)."""
    cells = {}
    methods = []
    for name, b in runs.items():
        parts = name.split("/")
        if len(parts) != 4 or parts[0] != "step":
            continue
        _, method, scene, regime = parts
        cells.setdefault((scene, regime), {})[method] = seconds_per_step(b) * 1e9
        if method not in methods:
            methods.append(method)
    return cells, methods, sorted(cells, key=group_key)


def group_key(group):
    """Sort key of a (scene, regime) group: by scene, then free flight, impact, contact."""
    order = ["free_flight", "impact", "contact"]
    scene, regime = group
    return scene, order.index(regime) if regime in order else len(order)


def steps_table(run_sets):
    """The time per step table of docs/performance.md, in Markdown (ns; one decimal below
    100 ns, none above), from one or more step_bench runs (one
    load_runs result each): a cell is the run's median, or the range "min–max" of the runs'
    medians. None without step_bench runs."""
    tables = [step_cells(runs) for runs in run_sets]
    tables = [t for t in tables if t[0]]
    if not tables:
        return None
    methods = []
    for _, ms, _ in tables:
        methods += [m for m in ms if m not in methods]
    groups = sorted({g for _, _, gs in tables for g in gs}, key=group_key)

    def fmt(ns):
        return f"{ns:.1f}" if ns < 100 else f"{ns:.0f}"

    def cell(g, m):
        values = [cells[g][m] for cells, _, _ in tables if g in cells and m in cells[g]]
        if not values:
            return "—"
        lo, hi = fmt(min(values)), fmt(max(values))
        return lo if lo == hi else f"{lo}–{hi}"

    lines = ["| method | " + " | ".join(f"{s} {r.replace('_', ' ')}" for s, r in groups) + " |",
             "|---|" + "---|" * len(groups)]
    for m in methods:
        lines.append(f"| {m} | " + " | ".join(cell(g, m) for g in groups) + " |")
    return "\n".join(lines)


def steps_chart(runs, out):
    cells, methods, groups = step_cells(runs)
    if not cells:
        return False
    width = 0.8 / max(1, len(methods))
    fig, ax = plt.subplots(figsize=(max(8, 1.4 * len(groups)), 5))
    cmap = plt.get_cmap("tab10")
    for i, m in enumerate(methods):
        xs, ys = [], []
        for g, key in enumerate(groups):
            if m in cells[key]:
                xs.append(g - 0.4 + (i + 0.5) * width)
                ys.append(cells[key][m])
        ax.bar(xs, ys, width=width, label=m, color=cmap(i % 10))
    ax.set_yscale("log")
    values = [v for c in cells.values() for v in c.values() if v > 0]
    ax.set_ylim(10 ** math.floor(math.log10(min(values))), 10 ** math.ceil(math.log10(max(values))))
    ax.set_xticks(range(len(groups)))
    ax.set_xticklabels([f"{s}\n{r}" for s, r in groups], fontsize=8)
    ax.set_ylabel("time per step [ns]")
    ax.set_title("nsts steppers: time per step (h = 1 ms; adaptive: per accepted step)")
    ax.grid(axis="y", which="both", alpha=0.3)
    ax.legend(fontsize=7, ncol=3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "perf_steps.png"), dpi=120)
    plt.close(fig)
    return True


def bead_chart(runs, out):
    series = {}
    for name, b in runs.items():
        for prefix, label in (("BM_bead_rest/", "at rest"), ("BM_bead_landing/", "landing")):
            if name.startswith(prefix):
                n = int(name[len(prefix):].split("/")[0])
                series.setdefault(label, []).append((n, seconds_per_step(b)))
    if not series:
        return False
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for label, pts in sorted(series.items()):
        pts.sort()
        xs, ys = [p[0] for p in pts], [p[1] for p in pts]
        ax.loglog(xs, ys, "o-", label=f"{label} (slope {slope(xs, ys):.2f})")
    ax.set_xlabel("beads N")
    ax.set_ylabel("time per step [s]")
    ax.set_title("bead column, Moreau–Jean, sparse path (h = 1 ms)")
    ax.grid(which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "perf_bead_scaling.png"), dpi=120)
    plt.close(fig)
    return True


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("json", nargs="+", help="Google Benchmark JSON files")
    ap.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "..", "docs",
                                                  "figures"))
    ap.add_argument("--table", action="store_true",
                    help="also print the time per step table (Markdown) to stdout")
    args = ap.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    runs = load_runs(args.json)
    if args.table:
        table = steps_table([load_runs([path]) for path in args.json])
        if table is not None:
            print(table)
    drew = [steps_chart(runs, args.out), bead_chart(runs, args.out)]
    if not any(drew):
        print("no step_bench or bead-column runs in the input", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
