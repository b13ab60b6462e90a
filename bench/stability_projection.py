#!/usr/bin/env python3
"""The position projection's energy gain against h on the elastic column (stability atlas).

Runs the example program `multibody` on the column of five balls with ρ = 1 (`--scene column
--n 5 --rho 1`, T = 5, the scene's other defaults) with `--integrator moreau-projected` and,
for comparison, `--integrator moreau`, over h = 2⁻⁶ … 2⁻¹⁴ and h = 1e-3, reads each trajectory
(`--csv`) and measures the energy E = Σ ½ m vᵢ² + m g qᵢ on every step. With ρ = 1 and θ = ½
Moreau–Jean conserves E through impacts to round-off, so every jump of E is a projection
lifting the column off the ground (ΔE = g τ₀, docs/stability_nonsmooth.md): the script counts
those jumps, their mean and largest size, and the total gain over [0, 5]. Draws, in
--figures/stability_projection.png, the mean and largest gain per projection and the total
gain against h with the predicted bound ½ m g h V (V the largest speed of the run) and slope 1,
and prints the table.

    stability_projection.py [--bin-dir DIR] [--figures DIR] [--quiet]

--bin-dir: the directory of `multibody` (a build's examples/ directory, or the build directory
itself); default build/release/examples of the source tree. Exit status 1 when a run fails or
what it measures contradicts the mechanism (Moreau–Jean drifting beyond round-off, the gain
per projection not of order 1 in h); 2 for bad arguments. Needs matplotlib (Debian 12:
/usr/bin/python3 with python3-matplotlib).
"""
import argparse
import csv
import math
import os
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after use("Agg"))

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

BALLS = 5
G = 9.81          # the scene's gravity (ball_column_parameters::g), m = 1
T = 5.0
STEPS = [2.0 ** -k for k in range(6, 15)] + [1e-3]
# A jump of E counts as a projection above this (round-off of E ≈ 32 is about 1e-14 per step).
JUMP = 1e-11
# Moreau–Jean's drift over the run must stay at round-off (per step ~1e-14, 81,920 steps).
PLAIN_DRIFT = 1e-9
ORDER_RANGE = (0.7, 1.3)  # fitted order of the mean gain per projection against h


def find_multibody(bin_dir):
    for cand in (os.path.join(bin_dir, "multibody"),
                 os.path.join(bin_dir, "examples", "multibody")):
        if os.path.isfile(cand) and os.access(cand, os.X_OK):
            return cand
    return None


def summary_fields(text):
    fields = {}
    for tok in text.split():
        if "=" in tok:
            k, v = tok.split("=", 1)
            fields[k] = v
    return fields


def run(exe, integrator, h, tmp):
    """One run; returns its measurements, or raises RuntimeError with the reason."""
    path = os.path.join(tmp, f"{integrator}_{h:.6e}.csv")
    cmd = [exe, "--scene", "column", "--n", str(BALLS), "--rho", "1", "--integrator", integrator,
           "--h", repr(h), "--T", repr(T), "--csv", path]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)}: exit {p.returncode}: {p.stdout}{p.stderr}".strip())
    f = summary_fields(p.stdout)
    if f.get("status") != "success":
        raise RuntimeError(f"{' '.join(cmd)}: status {f.get('status')}")
    energies, vmax = [], 0.0
    with open(path, newline="") as fh:
        reader = csv.reader(fh)
        header = next(reader)
        if len(header) != 1 + 2 * BALLS:
            raise RuntimeError(f"{path}: unexpected header {header}")
        for row in reader:
            x = [float(c) for c in row]
            q, v = x[1:1 + BALLS], x[1 + BALLS:]
            energies.append(sum(0.5 * vi * vi + G * qi for qi, vi in zip(q, v)))
            vmax = max(vmax, max(abs(vi) for vi in v))
    os.remove(path)
    if abs(energies[0] - float(f["energy0"])) > 1e-12 * abs(energies[0]):
        raise RuntimeError(f"energy of the CSV's first row {energies[0]!r} is not the summary's "
                           f"energy0 {f['energy0']}: the scene's data changed")
    jumps = [b - a for a, b in zip(energies, energies[1:])]
    gains = [d for d in jumps if d > JUMP]
    return dict(h=h, steps=len(jumps), total=energies[-1] - energies[0], vmax=vmax,
                projections=len(gains),
                mean=sum(gains) / len(gains) if gains else 0.0,
                max=max(gains) if gains else 0.0,
                min_jump=min(jumps) if jumps else 0.0)


def fit_order(hs, ys):
    pts = [(math.log(h), math.log(y)) for h, y in zip(hs, ys) if y > 0]
    n = len(pts)
    if n < 3:
        return float("nan")
    mx = sum(p[0] for p in pts) / n
    my = sum(p[1] for p in pts) / n
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    return sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx


def chart(rows, plain, path):
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.4))
    dy = sorted((r for r in rows if r["h"] != 1e-3), key=lambda r: r["h"])
    hs = [r["h"] for r in dy]
    ax.loglog(hs, [r["max"] for r in dy], "s-", color="tab:red",
              label="largest gain per projection")
    ax.loglog(hs, [r["mean"] for r in dy], "o-", color="tab:blue",
              label="mean gain per projection")
    ax.loglog(hs, [0.5 * G * r["h"] * r["vmax"] for r in dy], "k--", linewidth=1,
              label="½ m g h V (bound, one ball; V = max |v|)")
    ax.loglog(hs, [0.42 * G * h for h in hs], ":", color="grey", linewidth=1,
              label="0.42 m g h (slope 1)")
    ax.set_xlabel("h [s]")
    ax.set_ylabel("energy gained per projection [J]")
    ax.set_title("per ground projection (ΔE = g τ₀)", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7.5, loc="upper left")

    bx.loglog(hs, [r["total"] for r in dy], "o-", color="tab:blue",
              label="moreau-projected: E(5) − E(0)")
    one = [r for r in rows if r["h"] == 1e-3]
    if one:
        bx.loglog([1e-3], [one[0]["total"]], "D", color="tab:orange",
                  label=f"h = 1e-3: +{one[0]['total']:.3f}")
    pd = sorted((r for r in plain if r["h"] != 1e-3), key=lambda r: r["h"])
    bx.loglog([r["h"] for r in pd], [max(abs(r["total"]), 1e-16) for r in pd], "x:",
              color="tab:green", label="moreau (no projection): |E(5) − E(0)|")
    bx.set_xlabel("h [s]")
    bx.set_ylabel("energy gained over [0, 5] [J]")
    bx.set_title("over a fixed time", fontsize=10)
    bx.grid(True, which="both", alpha=0.3)
    bx.legend(fontsize=7.5, loc="center right")
    fig.suptitle("Position projection on the elastic column (5 balls, ρ = 1, θ = γ = ½, "
                 "E(0) = 31.88 J)", fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin-dir", default=os.path.join(ROOT, "build", "release", "examples"),
                    help="directory of the multibody example (default build/release/examples)")
    ap.add_argument("--figures", default=os.path.join(ROOT, "docs", "figures"),
                    help="directory of the PNG (default docs/figures)")
    ap.add_argument("--quiet", action="store_true", help="do not print the table")
    a = ap.parse_args()
    exe = find_multibody(a.bin_dir)
    if exe is None:
        print(f"stability_projection.py: no executable multibody in {a.bin_dir} "
              "(nor in its examples/)", file=sys.stderr)
        return 2
    os.makedirs(a.figures, exist_ok=True)
    rows, plain = [], []
    try:
        with tempfile.TemporaryDirectory() as tmp:
            for h in STEPS:
                rows.append(run(exe, "moreau-projected", h, tmp))
                plain.append(run(exe, "moreau", h, tmp))
    except RuntimeError as e:
        print(f"stability_projection.py: {e}", file=sys.stderr)
        return 1

    problems = []
    for r, p in zip(rows, plain):
        if abs(p["total"]) > PLAIN_DRIFT:
            problems.append(f"h = {r['h']:.4g}: moreau drifted by {p['total']:.3e} "
                            "(elastic, θ = ½: round-off expected)")
        if r["min_jump"] < -JUMP:
            problems.append(f"h = {r['h']:.4g}: the projected run lost {-r['min_jump']:.3e} "
                            "in one step (the projection only lifts)")
        if r["projections"] == 0:
            problems.append(f"h = {r['h']:.4g}: no projection gained energy")
    dy = [r for r in rows if r["h"] != 1e-3 and r["h"] <= 2.0 ** -9]
    order = fit_order([r["h"] for r in dy], [r["mean"] for r in dy])
    if not ORDER_RANGE[0] <= order <= ORDER_RANGE[1]:
        problems.append(f"fitted order of the mean gain per projection {order:.3f} outside "
                        f"{ORDER_RANGE}")

    path = os.path.join(a.figures, "stability_projection.png")
    chart(rows, plain, path)
    if not a.quiet:
        print("| h | steps | projections gaining | mean gain | mean / (m g h) | largest gain | "
              "largest / (m g h V) | E(5) − E(0) projected | moreau |")
        print("|---|---|---|---|---|---|---|---|---|")
        for r, p in sorted(zip(rows, plain), key=lambda x: -x[0]["h"]):
            hs = (f"2^-{round(-math.log2(r['h']))}" if r["h"] != 1e-3 else "1e-3")
            print(f"| {hs} | {r['steps']} | {r['projections']} | {r['mean']:.3e} | "
                  f"{r['mean'] / (G * r['h']):.3f} | {r['max']:.3e} | "
                  f"{r['max'] / (G * r['h'] * r['vmax']):.3f} | {r['total']:+.4f} | "
                  f"{p['total']:+.1e} |")
        print(f"fitted order of the mean gain per projection (h <= 2^-9): {order:.3f}")
    print(f"stability_projection.py: figure: {path}")
    for msg in problems:
        print(f"stability_projection.py: {msg}", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
