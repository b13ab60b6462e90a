#!/usr/bin/env python3
"""Stability maps of the smooth phases (docs/stability.md), measured with the example programs.

Runs the already-built examples (linear_oscillator, bouncing_ball, multibody, lcp_solve) and
draws, each measured point on its predicted curve:

- stability_theta.png: Moreau–Jean's energy factor per step against h·ω on the undamped stiff
  oscillator in free flight (k = 1e4, equilibrium 1e6 above the wall), for θ = 0, ¼, ½, ¾, 1, on
  the curves |R(ihω)|² = (1 + (1−θ)²h²ω²)/(1 + θ²h²ω²); and the damped map: the growth of the
  energy over many steps at points of the (h·ω, c) plane for θ = 0 and ¼, against the boundary
  c = (1 − 2θ)h k (m = 1) below which θ < ½ is unstable.
- stability_explicit.png: the same energy factor for the RK–Moreau hybrids, half-explicit (Euler,
  Heun, Kutta 3, RK4, Dormand–Prince 5) and implicit (Radau IIA 3, 5; Lobatto IIIA 2, 4, 6), on
  |R(ihω)|² with R(z) = 1 + z bᵀ(I − zA)⁻¹𝟙 computed from each tableau's coefficients (copied
  from include/nsts/integrators/tableaux.hpp), with the imaginary-axis limits marked.
- stability_gamma.png: the γ-prediction on the bouncing ball: the velocity error of the one step
  across an impact at a fraction σ of the step, against γ (predicted: O(1) below
  γ* = σ + |f|σ²h/(2|v_k|), O(h) above), and the errors of a whole run (h = 0.01, T = 5) against γ.
- stability_window.png: the window constant C of the Radau IIA 5 hybrid on the ball (h = 1/16,
  T = 5), C = 1e-30 … 1e20: the L1 error of q (predicted ∝ C below the boundary C = h⁻ᵖ, the
  order-1 plateau above), the windows of the accumulation (predicted ⌈1 + log₂(1/ε_U)⌉, within
  1) and the force evaluations; and the 5-ball column's penetration (h = 0.01: round-off below
  C = h⁻ᵖ, O(h) above).
- stability_adaptive.png: adaptive Moreau on the ball (T = 5, h₀ = 1e-3, atol = rtol = tol):
  the L1 error of q against tol for the paper's rule (predicted: a plateau) and the guarded one
  (falling with tol), and the guarded rule's depth at rest −q(5) against atol (about atol).
- stability_event_driven.png: where the event-driven integrator stops with event_accumulation
  (exit 1) before the ball's accumulation at 3, against tol, on the bound 2U⁺/(|a|(1 − ρ)),
  U⁺ = √(2|a|·10 atol); and the rest heuristic's error (≤ 20 atol, the test's bound). Not
  drawn (a note on stderr) when the examples were built without the sundials component.
- stability_lcp.png: lcp_solve on problem files written to a temporary directory: Lemke's pivots
  on Murty's problem (qᵢ = −(2ⁿ⁺¹ − 2ⁱ)) against n = 2 … 16 (predicted 2ⁿ, the cap
  max(8192, 100(n + 1)) from n = 14), and the dense PGS's sweeps on the bead column's Delassus
  matrix (q = −e₀, the all-active problem) against N (predicted ln(1e10)·4N²/π² ≈ 9.3 N², the
  10⁴-sweep cap from N ≈ 33).

Also prints a table of the window constant C on the ball and on the 5-ball column (windows,
errors, penetration). Every run must succeed (the event-driven runs without the heuristic must
end with event_accumulation, exit 1), every measured energy factor must match its formula to
1e-6 (relative), and every measured boundary, count or slope must agree with the prediction
docs/stability.md states (the bounds are in each function); otherwise the script exits 1 (2
when a program is missing).

    stability_maps.py [--bin-dir DIR] [--figures DIR] [--quiet]

Defaults: build/release/examples, docs/figures/ (paths of the source tree). Needs numpy and
matplotlib (Debian 12: /usr/bin/python3 with python3-matplotlib).
"""
import argparse
import csv
import math
import os
import subprocess
import sys
import tempfile

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after use("Agg"))

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RUN_TIMEOUT_S = 60.0
MATCH_TOL = 1e-6          # measured energy factor against its formula, relative

K = 1e4                   # stiffness of the stiff oscillator: ω = 100
OMEGA = math.sqrt(K)
Q_EQ = 1e6                # its equilibrium above the wall (load f = k·Q_EQ): never reached

S6 = math.sqrt(6.0)
S5 = math.sqrt(5.0)
# Butcher tableaux (A, b) of include/nsts/integrators/tableaux.hpp: (CLI name, integrator).
TABLEAUX = {
    "euler": ("he-rk-moreau", [[0.0]], [1.0]),
    "heun": ("he-rk-moreau", [[0, 0], [1, 0]], [0.5, 0.5]),
    "kutta3": ("he-rk-moreau", [[0, 0, 0], [0.5, 0, 0], [-1, 2, 0]], [1 / 6, 2 / 3, 1 / 6]),
    "rk4": ("he-rk-moreau", [[0, 0, 0, 0], [0.5, 0, 0, 0], [0, 0.5, 0, 0], [0, 0, 1, 0]],
            [1 / 6, 1 / 3, 1 / 3, 1 / 6]),
    "dopri5": ("he-rk-moreau",
               [[0, 0, 0, 0, 0, 0, 0],
                [1 / 5, 0, 0, 0, 0, 0, 0],
                [3 / 40, 9 / 40, 0, 0, 0, 0, 0],
                [44 / 45, -56 / 15, 32 / 9, 0, 0, 0, 0],
                [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729, 0, 0, 0],
                [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656, 0, 0],
                [35 / 384, 0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84, 0]],
               [35 / 384, 0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84, 0]),
    "radau3": ("rk-moreau", [[5 / 12, -1 / 12], [3 / 4, 1 / 4]], [3 / 4, 1 / 4]),
    "radau5": ("rk-moreau",
               [[(88 - 7 * S6) / 360, (296 - 169 * S6) / 1800, (-2 + 3 * S6) / 225],
                [(296 + 169 * S6) / 1800, (88 + 7 * S6) / 360, (-2 - 3 * S6) / 225],
                [(16 - S6) / 36, (16 + S6) / 36, 1 / 9]],
               [(16 - S6) / 36, (16 + S6) / 36, 1 / 9]),
    "lobatto2": ("rk-moreau", [[0, 0], [0.5, 0.5]], [0.5, 0.5]),
    "lobatto4": ("rk-moreau", [[0, 0, 0], [5 / 24, 1 / 3, -1 / 24], [1 / 6, 2 / 3, 1 / 6]],
                 [1 / 6, 2 / 3, 1 / 6]),
    "lobatto6": ("rk-moreau",
                 [[0, 0, 0, 0],
                  [(11 + S5) / 120, (25 - S5) / 120, (25 - 13 * S5) / 120, (-1 + S5) / 120],
                  [(11 - S5) / 120, (25 + 13 * S5) / 120, (25 + S5) / 120, (-1 - S5) / 120],
                  [1 / 12, 5 / 12, 5 / 12, 1 / 12]],
                 [1 / 12, 5 / 12, 5 / 12, 1 / 12]),
}
EXPLICIT = ["euler", "heun", "kutta3", "rk4", "dopri5"]
IMPLICIT = ["radau3", "radau5", "lobatto2", "lobatto4", "lobatto6"]
THETAS = [0.0, 0.25, 0.5, 0.75, 1.0]


class RunError(Exception):
    pass


def theta_growth(theta, y):
    return (1 + (1 - theta) ** 2 * y * y) / (1 + theta ** 2 * y * y)


def rk_R(name, z):
    _, A, b = TABLEAUX[name]
    A = np.array(A, dtype=complex)
    s = len(b)
    k = np.linalg.solve(np.eye(s) - z * A, np.ones(s, dtype=complex))
    return 1 + z * np.dot(np.array(b, dtype=complex), k)


def rk_growth(name, y):
    return abs(rk_R(name, 1j * y)) ** 2


def imaginary_limit(name, y_max=50.0, tol=1e-12):
    """First y ≥ 0.1 with |R(iy)|² > 1 + tol (scan by 1e-3, then bisection); 0 if at 0.1
    already, ∞ if none below y_max. (From 0.1: below, |R(iy)|² − 1 = O(y^(2p+2)) is round-off;
    tol: Lobatto IIIA's |R(iy)| = 1 to round-off.)"""
    def unstable(y):
        return rk_growth(name, y) > 1 + tol
    lo = 0.1
    if unstable(lo):
        return 0.0
    hi = lo
    while not unstable(hi):
        lo, hi = hi, hi + 1e-3
        if hi > y_max:
            return math.inf
    while hi - lo > 1e-13 * hi:
        mid = 0.5 * (lo + hi)
        if unstable(mid):
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi)


def parse_summary(stdout):
    for line in reversed(stdout.strip().splitlines()):
        if "status=" in line:
            try:
                return dict(kv.split("=", 1) for kv in line.split())
            except ValueError:
                continue
    return None


class Runner:
    def __init__(self, bin_dir, tmp):
        self.bin_dir = bin_dir
        self.tmp = tmp
        self.count = 0
        self.last_stderr = ""
        self.last_returncode = 0

    def run(self, prog, args, csv_out=False, expect_success=True):
        """Runs an example; returns (summary dict, rows of the CSV as float lists or None)."""
        path = os.path.join(self.bin_dir, prog)
        cmd = [path] + [str(a) for a in args]
        csv_path = None
        if csv_out:
            csv_path = os.path.join(self.tmp, f"run{self.count}.csv")
            cmd += ["--csv", csv_path]
        self.count += 1
        try:
            out = subprocess.run(cmd, capture_output=True, text=True, timeout=RUN_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            raise RunError(f"timeout: {' '.join(cmd)}")
        self.last_stderr, self.last_returncode = out.stderr, out.returncode
        summary = parse_summary(out.stdout)
        if summary is None:
            raise RunError(f"no summary line ({out.returncode}): {' '.join(cmd)}\n{out.stderr}")
        if expect_success and (out.returncode != 0 or summary.get("status") != "success"):
            raise RunError(f"status {summary.get('status')} (exit {out.returncode}): "
                           f"{' '.join(cmd)}\n{out.stderr}")
        rows = None
        if csv_path is not None and os.path.exists(csv_path):
            with open(csv_path) as fh:
                rows = [[float(x) for x in r] for r in list(csv.reader(fh))[1:]]
            os.remove(csv_path)
        return summary, rows

    def run_lcp(self, problem_file, args):
        """Runs lcp_solve on a problem file; returns (its status line as a dict, exit status).
        (Its summary is on stderr, z on stdout.)"""
        cmd = [os.path.join(self.bin_dir, "lcp_solve")] + [str(a) for a in args] + [problem_file]
        self.count += 1
        try:
            out = subprocess.run(cmd, capture_output=True, text=True, timeout=RUN_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            raise RunError(f"timeout: {' '.join(cmd)}")
        summary = parse_summary(out.stderr)
        if summary is None or out.returncode not in (0, 1):
            raise RunError(f"no status line ({out.returncode}): {' '.join(cmd)}\n{out.stderr}")
        return summary, out.returncode


def energy(q, v, k, q_eq):
    return 0.5 * v * v + 0.5 * k * (q - q_eq) ** 2


def factor_per_step(rows, k, q_eq):
    """Geometric mean of E_{n+1}/E_n over the rows (every step is event-free here)."""
    e = [energy(r[1], r[2], k, q_eq) for r in rows]
    n = len(e) - 1
    return (e[-1] / e[0]) ** (1.0 / n), e


def steps_for(predicted):
    """Steps for a free-flight measurement: up to 4, the energy kept within 1e±8·E₀."""
    if predicted == 1.0:
        return 4
    return max(1, min(4, int(8.0 / abs(math.log10(predicted)))))


def oscillator_args(h, n, extra):
    return ["--k", K, "--f", K * Q_EQ, "--q0", repr(Q_EQ + 1.0), "--v0", 0, "--rho", 1,
            "--h", repr(h), "--T", repr(n * h)] + extra


def measure_factor(runner, y, extra, predicted, label, mismatches):
    h = y / OMEGA
    n = steps_for(predicted)
    summary, rows = runner.run("linear_oscillator", oscillator_args(h, n, extra), csv_out=True)
    if summary.get("lcp_solves") not in ("0", None) or summary.get("critical_windows", "0") != "0":
        raise RunError(f"{label}, h omega = {y}: an event in free flight ({summary})")
    measured, _ = factor_per_step(rows, K, Q_EQ)
    if abs(measured / predicted - 1) > MATCH_TOL:
        mismatches.append(f"{label} h omega = {y:g}: measured {measured:.10g}, "
                          f"predicted {predicted:.10g}")
    return measured


# ---- θ-method --------------------------------------------------------------------------------

def save_figure(fig, figures, name):
    """Writes `fig` to figures/name (dpi 110, tight layout), closes it, returns the path."""
    fig.tight_layout()
    path = os.path.join(figures, name)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def factor_panel(ax, curves, yy, ys, measured, cmap, ylabel, title, legend_loc, cmap_top=0.85):
    """One panel of energy factors per step against h·ω: for each (label, key, growth) of
    `curves`, the predicted curve growth(y) over `yy` and the measured points measured[key] at
    `ys`, on log axes, coloured from cmap(0 … cmap_top). Returns the colours, in order."""
    colors = cmap(np.linspace(0, cmap_top, len(curves)))
    for (label, key, growth), col in zip(curves, colors):
        ax.plot(yy, [growth(y) for y in yy], color=col, lw=1.5, label=label)
        ax.plot(ys, measured[key], "o", color=col, mfc="none", ms=7)
    ax.axhline(1.0, color="k", lw=0.6, ls=":")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("h·ω")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.legend(loc=legend_loc, fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    return colors


def theta_maps(runner, figures, mismatches, log):
    ys = [0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 3.0, 5.0, 10.0]
    measured = {}
    for theta in THETAS:
        measured[theta] = [measure_factor(runner, y, ["--integrator", "moreau", "--theta", theta],
                                          theta_growth(theta, y), f"theta = {theta:g}",
                                          mismatches) for y in ys]
    log.append("θ-method, undamped, energy factor per step (✓: within 1e-6 of the formula):")
    log.append("  hω      " + "".join(f"θ={t:<10g}" for t in THETAS))
    for i, y in enumerate(ys):
        cells = []
        for t in THETAS:
            ok = abs(measured[t][i] / theta_growth(t, y) - 1) <= MATCH_TOL
            cells.append(f"{measured[t][i]:<8.4g}{'✓' if ok else '✗'}  ")
        log.append(f"  {y:<7g} " + "".join(cells))

    # The damped map: (hω, c/c*) points for θ = 0, ¼; growth of the energy over 400 steps.
    damped = []
    for theta in (0.0, 0.25):
        for y in (0.25, 0.5, 1.0, 1.5):
            h = y / OMEGA
            c_star = (1 - 2 * theta) * h * K
            for fac in (0.5, 0.8, 1.25, 2.0):
                c = fac * c_star
                if c * c >= 4 * K:
                    continue  # overdamped: outside the map
                lam = complex(-c / 2, math.sqrt(K - c * c / 4))
                R = abs((1 + (1 - theta) * h * lam) / (1 - theta * h * lam))
                # steps for a predicted change of 1e±6 in the energy (at most 400), and the
                # rate from the largest energy over the first and the last period (the energy
                # norm is not the map's eigen-norm when c > 0: compare like with like)
                n = min(400, math.ceil(6.0 / abs(math.log10(R * R))))
                m = math.ceil(2 * math.pi / y) + 1
                n = max(n, 3 * m)
                args = ["--integrator", "moreau", "--theta", theta, "--k", K, "--c", repr(c),
                        "--f", K * Q_EQ, "--q0", repr(Q_EQ + 1.0), "--rho", 1, "--h", repr(h),
                        "--T", repr(n * h)]
                _, rows = runner.run("linear_oscillator", args, csv_out=True)
                e = [energy(r[1], r[2], K, Q_EQ) for r in rows]
                first, last = max(e[:m]), max(e[-m:])
                rate = (last / first) ** (1.0 / (len(e) - m))
                damped.append((theta, y, fac, R * R, rate))
    log.append("θ-method, damped (c = factor·c*, c* = (1 − 2θ)hk): energy factor per step, "
               "predicted |R(hλ)|² / measured (first against last period of the run):")
    for theta, y, fac, pred, rate in damped:
        log.append(f"  θ = {theta:<4g} hω = {y:<5g} c/c* = {fac:<5g} {pred:.5f} / {rate:.5f}"
                   f"  {'unstable' if rate > 1 else 'stable'}")
        if (rate > 1) != (pred > 1):
            mismatches.append(f"damped theta = {theta} h omega = {y} c/c* = {fac}: measured "
                              f"{rate:.6f}, predicted {pred:.6f}")

    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(12.5, 5))
    colors = factor_panel(
        ax, [(f"θ = {t:g}", t, lambda y, t=t: theta_growth(t, y)) for t in THETAS],
        np.logspace(-2, 1.15, 300), ys, measured, plt.cm.viridis,
        "energy factor per step  E$_{n+1}$/E$_n$",
        "Moreau–Jean in free flight, undamped (k = 1e4)\n"
        "lines: |R(ihω)|² = (1+(1−θ)²h²ω²)/(1+θ²h²ω²); circles: measured", "upper left",
        cmap_top=0.9)

    yy = np.linspace(0, 1.7, 100)
    for theta, col in ((0.0, "C0"), (0.25, "C1")):
        # boundary c = (1 − 2θ)hk, as c/ω = (1 − 2θ)·hω (m = 1)
        ax2.plot(yy, (1 - 2 * theta) * yy, color=col, lw=1.5,
                 label=f"θ = {theta:g}: c/ω = (1 − 2θ)·hω")
        for t, y, fac, pred, rate in damped:
            if t != theta:
                continue
            cw = fac * (1 - 2 * theta) * y  # c/ω
            ax2.plot(y, cw, "o" if rate <= 1 else "x", color=col, ms=8,
                     mfc="none" if rate <= 1 else col)
    ax2.plot([], [], "ko", mfc="none", label="measured: energy decays")
    ax2.plot([], [], "kx", label="measured: energy grows")
    ax2.set_xlabel("h·ω")
    ax2.set_ylabel("c/ω   (m = 1)")
    ax2.set_title("θ < ½ with damping c: stable above the line\n"
                  "(energy growth over a run at c = ½, 0.8, 1.25, 2 × the boundary)")
    ax2.legend(fontsize=9, loc="upper left")
    ax2.grid(True, alpha=0.3)
    return save_figure(fig, figures, "stability_theta.png")


# ---- RK–Moreau hybrids -----------------------------------------------------------------------

def explicit_maps(runner, figures, mismatches, log):
    ys = [0.1, 0.3, 0.6, 0.9, 1.2, 1.6, 2.0, 2.5, 2.8, 3.2, 5.0]
    limits = {name: imaginary_limit(name) for name in TABLEAUX}
    measured = {}
    for name in EXPLICIT + IMPLICIT:
        integ = TABLEAUX[name][0]
        measured[name] = [measure_factor(runner, y, ["--integrator", integ, "--tableau", name],
                                         rk_growth(name, y), name, mismatches) for y in ys]
    log.append("RK–Moreau hybrids: imaginary-axis limit (first y with |R(iy)| > 1) and energy "
               "factor per step at hω = " + ", ".join(f"{y:g}" for y in (1.2, 2.5, 3.2, 5.0)) + ":")
    for name in EXPLICIT + IMPLICIT:
        lim = limits[name]
        lim_s = "none" if lim == 0 else ("∞" if math.isinf(lim) else f"{lim:.6f}")
        vals = "  ".join(f"{measured[name][ys.index(y)]:.4g}" for y in (1.2, 2.5, 3.2, 5.0))
        log.append(f"  {name:<9} limit {lim_s:<9} {vals}")

    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(12.5, 5))
    yy = np.logspace(-1, math.log10(6.0), 400)
    curves = lambda names: [(n, n, lambda y, n=n: rk_growth(n, y)) for n in names]  # noqa: E731
    colors = factor_panel(ax, curves(EXPLICIT), yy, ys, measured, plt.cm.plasma,
                          "energy factor per step  E$_{n+1}$/E$_n$",
                          "half-explicit RK–Moreau, free flight (k = 1e4)\n"
                          "lines: |R(ihω)|² from the tableau; circles: measured; dashed: limits",
                          "upper left")
    for name, col in zip(EXPLICIT, colors):
        if 0 < limits[name] < math.inf:
            ax.axvline(limits[name], color=col, lw=0.8, ls="--")
    ax.set_ylim(1e-2, 1e4)
    factor_panel(ax2, curves(IMPLICIT), yy, ys, measured, plt.cm.viridis,
                 "energy factor per step",
                 "implicit RK–Moreau (A-stable): |R(ihω)| ≤ 1 for every hω\n"
                 "Lobatto IIIA: = 1 (the three curves coincide); Radau IIA: < 1", "lower left")
    return save_figure(fig, figures, "stability_explicit.png"), limits


# ---- γ-prediction ----------------------------------------------------------------------------

def gamma_maps(runner, figures, mismatches, log):
    f, rho, h = -2.0, 0.5, 1.0 / 64
    gammas = [j / 64 for j in range(65)]
    sigmas = [0.2, 0.45, 0.7, 0.95]
    one_step = {}
    for sigma in sigmas:
        s = sigma * h
        qk, vk = 2 * s - s * s, -2 + 2 * s           # the paper's ball before its impact at t = 1
        g_star = sigma + abs(f) * sigma ** 2 * h / (2 * abs(vk))
        v_exact = -rho * (-2.0) + f * (1 - sigma) * h  # v(t_k + h⁺)
        errs = []
        for g in gammas:
            _, rows = runner.run("bouncing_ball", ["--gamma", g, "--q0", repr(qk), "--v0", repr(vk),
                                                   "--h", repr(h), "--T", repr(h)], csv_out=True)
            if len(rows) != 2:
                raise RunError(f"one step expected, got {len(rows) - 1}")
            errs.append(abs(v_exact - rows[-1][2]))
        one_step[sigma] = (g_star, errs)
        big = -(1 + rho) * (vk + h * f * sigma)
        small = h * f * (1 - sigma - rho * sigma)
        for g, e in zip(gammas, errs):
            pred = abs(small) if g > g_star else abs(big)
            if abs(g - g_star) > 1e-9 and abs(e - pred) > 1e-9:
                mismatches.append(f"gamma = {g} sigma = {sigma}: |e_v| = {e}, predicted {pred}")
    log.append(f"γ-prediction, one step across the impact (h = 1/64): γ* = σ + |f|σ²h/(2|v_k|)")
    for sigma in sigmas:
        g_star, errs = one_step[sigma]
        first = next(g for g, e in zip(gammas, errs) if e < 1.0)
        log.append(f"  σ = {sigma:<5g} γ* = {g_star:.5f}  first grid γ with |e_v| < 1: "
                   f"{first:.5f}   |e_v| {errs[0]:.4f} → {errs[-1]:.4f}")

    # A whole run: the paper's ball, h = 0.01, T = 5.
    gg = [j / 50 for j in range(51)]
    whole = {"err_q_L1": [], "err_v_L1": [], "penetration": []}
    for g in gg:
        summary, rows = runner.run("bouncing_ball", ["--gamma", g, "--h", 0.01, "--T", 5],
                                   csv_out=True)
        whole["err_q_L1"].append(float(summary["err_q_L1"]))
        whole["err_v_L1"].append(float(summary["err_v_L1"]))
        whole["penetration"].append(max(0.0, -min(r[1] for r in rows)))
    log.append("γ-prediction, whole run (paper's ball, h = 0.01, T = 5): γ, err_q_L1, err_v_L1, "
               "max penetration")
    for j in (0, 10, 20, 25, 30, 40, 50):
        log.append(f"  {gg[j]:<5g} {whole['err_q_L1'][j]:.4e} {whole['err_v_L1'][j]:.4e} "
                   f"{whole['penetration'][j]:.4e}")

    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(12.5, 5))
    colors = plt.cm.viridis(np.linspace(0, 0.85, len(sigmas)))
    for sigma, col in zip(sigmas, colors):
        g_star, errs = one_step[sigma]
        ax.plot(gammas, errs, "o", color=col, mfc="none", ms=5, label=f"σ = {sigma:g}")
        s = sigma * h
        vk = -2 + 2 * s
        big = abs((1 + rho) * (vk + h * f * sigma))
        small = abs(h * f * (1 - sigma - rho * sigma))
        ax.plot([0, g_star, g_star, 1], [big, big, small, small], color=col, lw=1.2)
    ax.set_yscale("log")
    ax.set_xlabel("γ")
    ax.set_ylabel("|e$_v$| after the impact step")
    ax.set_title("bouncing ball, one step of h = 1/64 across an impact at σh\n"
                 "lines: (1+ρ)|v$_k$+hfσ| below γ* = σ + |f|σ²h/(2|v$_k$|), "
                 "h|f||1−σ−ρσ| above")
    ax.legend(fontsize=9)
    ax.grid(True, which="both", alpha=0.3)

    ax2.plot(gg, whole["err_q_L1"], "o-", ms=4, label="L1 error of q")
    ax2.plot(gg, whole["err_v_L1"], "s-", ms=4, label="L1 error of v")
    ax2.plot(gg, whole["penetration"], "^-", ms=4, label="max penetration")
    ax2.set_yscale("log")
    ax2.set_xlabel("γ")
    ax2.set_title("whole run: paper's ball, h = 0.01, T = 5 (θ = ½)\n"
                  "each step of the staircase: one more impact forecast on time")
    ax2.legend(fontsize=9)
    ax2.grid(True, which="both", alpha=0.3)
    return save_figure(fig, figures, "stability_gamma.png")


# ---- window constant C -----------------------------------------------------------------------

def window_table(runner, log):
    log.append("window constant C: ball (radau5 hybrid, h = 1/16, T = 5) | 5-ball column "
               "(h = 0.01, T = 3), radau5 hybrid and half-explicit rk4 hybrid")
    log.append("  C      | ball: windows err_q_L1  fevals | column radau5: windows max_pen  "
               "fevals loc_steps | column rk4: windows max_pen  fevals loc_steps")
    for C in ("1e-30", "1e-6", "1", "1e3", "1e6", "1e20"):
        b, _ = runner.run("bouncing_ball", ["--integrator", "rk-moreau", "--tableau", "radau5",
                                            "--C", C, "--h", 0.0625, "--T", 5])
        row = f"  {C:<6} | {b['critical_windows']:>13} {float(b['err_q_L1']):.2e} " \
              f"{b['force_evaluations']:>6} |"
        for integ, tab in (("rk-moreau", "radau5"), ("he-rk-moreau", "rk4")):
            c, _ = runner.run("multibody", ["--scene", "column", "--integrator", integ,
                                            "--tableau", tab, "--C", C, "--h", 0.01, "--T", 3])
            row += f" {c['critical_windows']:>21} {float(c['max_penetration']):.2e} " \
                   f"{c['force_evaluations']:>6} {c['event_location_steps']:>9} |"
        log.append(row)
    m, _ = runner.run("bouncing_ball", ["--h", 0.0625, "--T", 5])
    log.append(f"  (Moreau–Jean θ = γ = ½ on the ball at h = 1/16: err_q_L1 "
               f"{float(m['err_q_L1']):.2e})")


def window_maps(runner, figures, mismatches, log):
    """stability_window.png: the ball's L1 error of q, its windows and force evaluations against
    C (Radau IIA 5 hybrid, h = 1/16, T = 5), and the 5-ball column's penetration (h = 0.01)."""
    h, p, s, kappa, eps = 0.0625, 5, 2.0, 10.0, 2.0 ** -52
    boundary = h ** -p                                    # C h^(p+1) = h
    floor = math.sqrt(2 * s * 64 * eps)                   # √(2sδ_q), δ_q = 64ε (|q| ≤ 1)

    def windows_predicted(C):
        w = max(min(C * h ** (p + 1), h), 100 * eps * 3.0)  # t ≈ 3: the accumulation
        eps_u = max(kappa * w * s, floor) + 64 * eps
        return max(1, math.ceil(1 + math.log2(1 / eps_u)))

    Cs = sorted(set([10.0 ** e for e in range(-30, 21)] +
                    [10.0 ** (e / 4) for e in range(17, 28) if e % 4]))
    ball = []
    for C in Cs:
        b, _ = runner.run("bouncing_ball", ["--integrator", "rk-moreau", "--tableau", "radau5",
                                            "--C", repr(C), "--h", h, "--T", 5])
        ball.append((C, int(b["critical_windows"]), windows_predicted(C), float(b["err_q_L1"]),
                     int(b["force_evaluations"])))
    m, _ = runner.run("bouncing_ball", ["--h", h, "--T", 5])
    err_mj = float(m["err_q_L1"])
    hc = 0.01
    col_boundary = hc ** -p
    col = []
    for e in list(range(-30, 0, 5)) + list(range(0, 21)):
        c, _ = runner.run("multibody", ["--scene", "column", "--integrator", "rk-moreau",
                                        "--tableau", "radau5", "--C", repr(10.0 ** e),
                                        "--h", hc, "--T", 3])
        col.append((10.0 ** e, float(c["max_penetration"]), int(c["critical_windows"])))

    by_c = {C: (n, npred, err, fe) for C, n, npred, err, fe in ball}
    err_top = by_c[1e20][2]
    for C, n, npred, err, fe in ball:
        if abs(n - npred) > 1:
            mismatches.append(f"window C = {C:g}: {n} windows, predicted {npred}")
        if C >= boundary and (n != 1 or abs(err / err_top - 1) > 1e-9):
            mismatches.append(f"window C = {C:g} >= h^-p: {n} windows, error {err:.3e} "
                              f"(predicted 1 window, C = 1e20's {err_top:.3e})")
    slope = math.log10(by_c[1e4][2] / by_c[1.0][2]) / 4
    if not 0.9 <= slope <= 1.1:
        mismatches.append(f"window: error against C from 1 to 1e4 has slope {slope:.3f}, "
                          f"predicted 1")
    for C, pen, _ in col:
        if C <= 1e3 and pen > 1e-12:
            mismatches.append(f"column C = {C:g}: penetration {pen:.2e}, predicted round-off")
        if C >= col_boundary and pen < 0.1 * hc:
            mismatches.append(f"column C = {C:g} >= h^-p: penetration {pen:.2e}, "
                              f"predicted O(h)")
    log.append(f"window constant C, ball (radau5 hybrid, h = 1/16, T = 5; boundary h^-p = "
               f"{boundary:.4g}): C, windows (predicted), err_q_L1, force evaluations")
    for C, n, npred, err, fe in ball:
        if C in (1e-30, 1e-6, 1e-3, 1.0, 1e3, 1e4, 1e5, 10 ** 5.5, 1e6, 1e20):
            log.append(f"  {C:<9.3g} {n:>3} ({npred:>2})  {err:.3e}  {fe}")
    log.append(f"  slope of the error from C = 1 to 1e4: {slope:.3f} (predicted 1); "
               f"Moreau–Jean: {err_mj:.3e}")
    log.append(f"  column (radau5, h = 0.01, boundary {col_boundary:.3g}): max penetration "
               + ", ".join(f"{C:g}: {pen:.1e}" for C, pen, _ in col
                           if C in (1e-30, 1.0, 1e6, 1e9, 1e10, 1e20)))

    fig, (ax, ax2, ax3) = plt.subplots(1, 3, figsize=(18, 5.2))
    cc = [b[0] for b in ball]
    ax.plot(cc, [b[3] for b in ball], "o", mfc="none", ms=6, label="measured L1 error of q")
    lc = np.logspace(-3, math.log10(boundary), 50)
    ax.plot(lc, by_c[1.0][2] * lc, "-", color="C1", lw=1.2,
            label=f"∝ C (through C = 1; measured slope {slope:.2f})")
    ax.axhline(err_mj, color="C2", lw=1, ls="--",
               label=f"Moreau–Jean θ = γ = ½, same h ({err_mj:.3f})")
    ax.axvline(boundary, color="r", lw=1, ls=":", label=f"boundary C = h⁻⁵ = {boundary:.3g}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("window constant C")
    ax.set_ylabel("L1 error of q over [0, 5]")
    ax.set_title("ball, Radau IIA 5 hybrid, h = 1/16: predicted error ∝ C\n"
                 "below C = h⁻ᵖ, one Moreau step per event (order 1) above")
    ax.legend(fontsize=8, loc="upper left")
    ax.grid(True, which="both", alpha=0.3)

    ax2.plot(cc, [b[1] for b in ball], "o", mfc="none", ms=6, color="C0",
             label="windows (measured)")
    ax2.plot(cc, [b[2] for b in ball], "-", color="C0", lw=1,
             label="predicted ⌈1 + log₂(1/ε_U)⌉")
    ax2.axvline(boundary, color="r", lw=1, ls=":", label="C = h⁻⁵")
    ax2.set_xscale("log")
    ax2.set_xlabel("window constant C")
    ax2.set_ylabel("critical windows of the run")
    ax2b = ax2.twinx()
    ax2b.plot(cc, [b[4] for b in ball], "s", ms=4, color="C3", label="force evaluations")
    ax2b.set_ylabel("force evaluations", color="C3")
    hs, ls_ = ax2.get_legend_handles_labels()
    hs2, ls2 = ax2b.get_legend_handles_labels()
    ax2.legend(hs + hs2, ls_ + ls2, fontsize=8, loc="lower left")
    c_floor = floor / (kappa * s * h ** (p + 1))
    ax2.set_title(f"ball: windows of the accumulation, predicted constant (the floor\n"
                  f"√(2sδ_q)) below C ≈ {c_floor:.2g}: a tiny C never stalls")
    ax2.grid(True, which="both", alpha=0.3)

    ax3.plot([c[0] for c in col], [c[1] for c in col], "o-", ms=5, mfc="none",
             label="max penetration (measured)")
    ax3.axvline(col_boundary, color="r", lw=1, ls=":", label="boundary C = h⁻⁵ = 1e10")
    ax3.axhline(hc, color="C2", lw=1, ls="--", label="h")
    ax3.set_xscale("log")
    ax3.set_yscale("log")
    ax3.set_xlabel("window constant C")
    ax3.set_ylabel("max penetration over [0, 3]")
    ax3.set_title("5-ball column, Radau IIA 5 hybrid, h = 0.01: predicted\n"
                  "round-off below C = h⁻⁵, Moreau–Jean's O(h) above")
    ax3.legend(fontsize=8, loc="center left")
    ax3.grid(True, which="both", alpha=0.3)
    return save_figure(fig, figures, "stability_window.png")


# ---- adaptive Moreau -------------------------------------------------------------------------

def adaptive_maps(runner, figures, mismatches, log):
    """stability_adaptive.png: the L1 error of q against tol for the paper's rule and the guarded
    one (the ball, T = 5, h0 = 1e-3, atol = rtol = tol), and the guarded rule's depth at rest."""
    tols = [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8]
    errs = {"adaptive-moreau-paper": [], "adaptive-moreau": []}
    work = {"adaptive-moreau-paper": [], "adaptive-moreau": []}
    for integ in errs:
        for tol in tols:
            b, _ = runner.run("bouncing_ball", ["--integrator", integ, "--atol", tol,
                                                "--rtol", tol, "--h", 1e-3, "--T", 5])
            errs[integ].append(float(b["err_q_L1"]))
            work[integ].append(int(b["force_evaluations"]))
    rest_tols = [3e-2, 1e-2, 3e-3] + tols
    depth, worst = [], []
    for tol in rest_tols:
        b, rows = runner.run("bouncing_ball", ["--integrator", "adaptive-moreau", "--atol", tol,
                                               "--rtol", tol, "--h", 1e-3, "--T", 5],
                             csv_out=True)
        depth.append(-rows[-1][1])
        worst.append(-float(b["min_q"]))

    paper, guarded = errs["adaptive-moreau-paper"], errs["adaptive-moreau"]
    for j in (tols.index(1e-6), tols.index(1e-8)):   # the test's plateau criterion
        if not (paper[j] > 0.1 * paper[0] and paper[j] > 1e-3):
            mismatches.append(f"adaptive paper's rule tol = {tols[j]:g}: error {paper[j]:.2e} "
                              f"fell (predicted a plateau above 0.1 x {paper[0]:.2e} and 1e-3)")
    slope = np.polyfit(np.log10(tols), np.log10(guarded), 1)[0]
    if any(b >= a for a, b in zip(guarded, guarded[1:])) or not 0.7 <= slope <= 1.3:
        mismatches.append(f"adaptive guarded rule: errors {guarded} (slope {slope:.2f}): "
                          f"predicted falling with tol")
    for tol, d in zip(rest_tols, depth):
        if not 0.1 <= d / tol <= 1.5 or (tol >= 3e-3 and d / tol < 0.9):
            mismatches.append(f"adaptive guarded rule tol = {tol:g}: depth at rest {d / tol:.2f} "
                              f"atol (predicted about atol: [0.1, 1.5], >= 0.9 for tol >= 3e-3)")
    log.append("adaptive Moreau, ball (T = 5, h0 = 1e-3, atol = rtol = tol): L1 error of q "
               "(force evaluations), paper's rule | guarded rule")
    for j, tol in enumerate(tols):
        log.append(f"  {tol:<6g} {paper[j]:.2e} ({work['adaptive-moreau-paper'][j]:>4}) | "
                   f"{guarded[j]:.2e} ({work['adaptive-moreau'][j]:>4})")
    log.append(f"  guarded: fitted slope of the error against tol {slope:.2f}")
    log.append("  guarded, depth at rest −q(5) / atol: " +
               ", ".join(f"{t:g}: {d / t:.2f}" for t, d in zip(rest_tols, depth)) +
               "   (max penetration / atol: " +
               ", ".join(f"{w / t:.2f}" for t, w in zip(rest_tols, worst)) + ")")

    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(12.5, 5))
    ax.plot(tols, paper, "x-", ms=8, color="C3", label="paper's rule (adaptive-moreau-paper)")
    ax.plot(tols, guarded, "o-", mfc="none", ms=7, color="C0",
            label=f"guarded rule, the default (adaptive-moreau; slope {slope:.2f})")
    ax.plot(tols, tols, ":", color="k", lw=1, label="error = tol")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_ylim(top=5.0)
    ax.invert_xaxis()
    ax.set_xlabel("tol  (atol = rtol)")
    ax.set_ylabel("L1 error of q over [0, 5]")
    ax.set_title("bouncing ball, adaptive Moreau: predicted a plateau for the paper's\n"
                 "rule (steps jump past impacts), an error falling with tol when guarded")
    ax.legend(fontsize=8, loc="lower left")
    ax.grid(True, which="both", alpha=0.3)

    ax2.plot(rest_tols, depth, "o", mfc="none", ms=7, color="C0",
             label="depth at rest −q(T = 5)")
    ax2.plot(rest_tols, worst, "^", ms=5, color="C1", label="max penetration of the run")
    tt = np.array([min(rest_tols), max(rest_tols)])
    ax2.plot(tt, tt, "-", color="k", lw=1.2, label="penetration = atol (predicted)")
    ax2.fill_between(tt, 0.1 * tt, 1.5 * tt, color="0.85", label="[0.1, 1.5] atol (the test)")
    ax2.set_xscale("log")
    ax2.set_yscale("log")
    ax2.invert_xaxis()
    ax2.set_xlabel("atol  (= rtol)")
    ax2.set_ylabel("depth below the ground")
    ax2.set_title("guarded rule: predicted at rest about atol below the ground\n"
                  "(the guard bounds each step's new penetration only)")
    ax2.legend(fontsize=8, loc="upper right")
    ax2.grid(True, which="both", alpha=0.3)
    return save_figure(fig, figures, "stability_adaptive.png")


# ---- event-driven ----------------------------------------------------------------------------

def event_driven_maps(runner, figures, mismatches, log):
    """stability_event_driven.png: where the event-driven integrator stops at the ball's Zeno
    accumulation (t∞ = 3) against tol, and the rest heuristic's error against tol."""
    a, rho, t_inf = 2.0, 0.5, 3.0
    tols = [10.0 ** (-e / 2) for e in range(8, 21)]      # 1e-4 … 1e-10
    # A build without the sundials component rejects the integrator (exit 2): no figure then.
    probe = subprocess.run([os.path.join(runner.bin_dir, "bouncing_ball"), "--integrator",
                            "event-driven", "--T", "0.01"], capture_output=True, text=True,
                           timeout=RUN_TIMEOUT_S)
    if probe.returncode == 2 and "no SUNDIALS" in probe.stderr:
        log.append("event-driven: this build has no SUNDIALS (the sundials component): "
                   "stability_event_driven.png not drawn")
        print("stability_maps.py: bouncing_ball has no event-driven integrator (no SUNDIALS): "
              "stability_event_driven.png not drawn", file=sys.stderr)
        return None

    def bound(tol):                                      # 2U⁺/(|a|(1 − ρ)), U⁺ = √(2|a|·10 atol)
        return 2 * math.sqrt(2 * a * 10 * tol) / (a * (1 - rho))

    stops, heur = [], []
    for tol in tols:
        args = ["--integrator", "event-driven", "--atol", repr(tol), "--rtol", repr(tol),
                "--h", 1 / 64, "--T", 5]
        g, _ = runner.run("bouncing_ball", args, expect_success=False)
        line = [ln for ln in runner.last_stderr.splitlines() if "integration stopped at t =" in ln]
        if runner.last_returncode != 1 or g.get("status") != "event_accumulation" or not line:
            raise RunError(f"event-driven tol = {tol:g}: status {g.get('status')} (exit "
                           f"{runner.last_returncode}), expected event_accumulation (exit 1)")
        t_stop = float(line[-1].split("t =")[1].split(":")[0])
        r, _ = runner.run("bouncing_ball", args + ["--rest-heuristic"])
        stops.append((t_stop, int(g["force_evaluations"])))
        heur.append((float(r["err_q_inf"]), float(r["err_q_L1"]), int(r["force_evaluations"])))
        ratio = (t_inf - t_stop) / bound(tol)
        if not 0 < ratio <= 1.2:
            mismatches.append(f"event-driven tol = {tol:g}: stops at {t_stop}, 3 − t = "
                              f"{ratio:.2f} x the predicted bound (the test: within 1.2)")
        if heur[-1][0] > 20 * tol or heur[-1][2] - stops[-1][1] > 50:
            mismatches.append(f"event-driven rest heuristic tol = {tol:g}: max q error "
                              f"{heur[-1][0]:.2e} (bound 20 atol), {heur[-1][2]} force "
                              f"evaluations against the guard's {stops[-1][1]} (at most 50 more)")
    log.append("event-driven, ball (atol = rtol = tol, grid 1/64): tol, stop t, (3 − t)/bound "
               "2U⁺/(|a|(1 − ρ)), rest heuristic max q error / atol, force evaluations "
               "guard / heuristic")
    for tol, (t, fe), (eq, _, fh) in zip(tols, stops, heur):
        log.append(f"  {tol:<8.2g} {t:.6f}  {(t_inf - t) / bound(tol):.2f}  {eq / tol:6.2f}  "
                   f"{fe} / {fh}")

    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(12.5, 5))
    tt = np.logspace(-10, -4, 50)
    ax.plot(tols, [t_inf - t for t, _ in stops], "o", mfc="none", ms=7,
            label="measured: 3 − t at event_accumulation")
    ax.plot(tt, [bound(t) for t in tt], "-", color="C1", lw=1.2,
            label="predicted bound 2U⁺/(|a|(1 − ρ)), U⁺ = √(2|a|·10 atol)")
    ax.plot(tt, [rho * bound(t) for t in tt], ":", color="C1", lw=1,
            label="ρ × the bound (the bounce before was above 10 atol)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.invert_xaxis()
    ax.set_xlabel("tol  (atol = rtol)")
    ax.set_ylabel("3 − t_stop  (time short of the accumulation)")
    ax.set_title("bouncing ball, event-driven (CVODE): predicted stop at most\n"
                 "2U⁺/(|a|(1 − ρ)) = O(√atol) before t∞ = 3 (Zeno), exit 1")
    ax.legend(fontsize=8, loc="upper right")
    ax.grid(True, which="both", alpha=0.3)

    ax2.plot(tols, [e[0] for e in heur], "o", mfc="none", ms=7, label="max q error on the grid")
    ax2.plot(tols, [e[1] for e in heur], "s", mfc="none", ms=6, label="L1 error of q")
    ax2.plot(tt, 10 * tt, "-", color="C2", lw=1.2, label="10 atol (the neglected bounces)")
    ax2.plot(tt, 20 * tt, "--", color="C3", lw=1, label="20 atol (the test's bound)")
    ax2.set_xscale("log")
    ax2.set_yscale("log")
    ax2.invert_xaxis()
    ax2.set_xlabel("tol  (atol = rtol)")
    ax2.set_ylabel("error of q over [0, 5]")
    ax2.set_title("with --rest-heuristic: reaches T = 5 (success); predicted q error\n"
                  "≤ 10 atol after the closing, O(atol) over the run")
    ax2.legend(fontsize=8, loc="upper right")
    ax2.grid(True, which="both", alpha=0.3)
    return save_figure(fig, figures, "stability_event_driven.png")


# ---- LCP backends ----------------------------------------------------------------------------

def write_lcp(path, W, q):
    """A problem file of lcp_solve (nsts/lcp/lcp_file.hpp): n, then W row by row, then q."""
    with open(path, "w") as fh:
        fh.write(f"{len(q)}\n")
        for row in W:
            fh.write(" ".join(repr(float(x)) for x in row) + "\n")
        fh.write(" ".join(repr(float(x)) for x in q) + "\n")


def lcp_maps(runner, figures, mismatches, log):
    """stability_lcp.png: Lemke's pivots on Murty's problem against n, and (dense) PGS's sweeps on
    the bead column's all-active landing problem against N, each against its cap."""
    # (a) Murty: M upper triangular, 1 on the diagonal, 2 above; qᵢ = −(2ⁿ⁺¹ − 2ⁱ) (i = 1..n):
    # exactly 2ⁿ pivots (tests/lcp/lcp_catalogue.hpp, murty(n, true)); q = −𝟙 (murty(n, false),
    # all ratios tie) takes 2. Cap: lemke_lcp::pivot_limit, max(8192, 100(n + 1)).
    ns = list(range(2, 17))
    murty = []
    for n in ns:
        M = [[1.0 if i == j else (2.0 if j > i else 0.0) for j in range(n)] for i in range(n)]
        path = os.path.join(runner.tmp, f"murty{n}.lcp")
        write_lcp(path, M, [-(2.0 ** (n + 1) - 2.0 ** (i + 1)) for i in range(n)])
        r, _ = runner.run_lcp(path, ["--solver", "lemke"])
        write_lcp(path, M, [-1.0] * n)
        e, _ = runner.run_lcp(path, ["--solver", "lemke"])
        cap = max(8192, 100 * (n + 1))
        murty.append((n, int(r["iterations"]), r["status"], cap, int(e["iterations"]),
                      e["status"]))
        expected = ("solved", 2 ** n) if 2 ** n <= cap else ("iteration_limit", cap)
        if (r["status"], int(r["iterations"])) != expected:
            mismatches.append(f"Lemke on Murty n = {n}: {r['status']} after {r['iterations']} "
                              f"pivots, predicted {expected[0]} after {expected[1]}")
        if e["status"] != "solved":
            mismatches.append(f"Lemke on Murty q = -1, n = {n}: {e['status']}")

    # (b) PGS on the bead column (bead_column.hpp, m = 1): W = tridiag(−1, 2, −1), W₀₀ = 1; the
    # all-active problem of the column at rest under its load, q = −e₀ (the ground contact; the
    # solution zᵢ = N − i), from z = 0, lcp_solve's dense pgs (pgs_lcp: the PSOR engine,
    # tolerance 1e-10 and cap 10⁴ of sparse_pgs_lcp, which the stepper uses).
    cap_sweeps = 10000
    Ns = [2, 3, 4, 5, 6, 8, 10, 12, 15, 18, 20, 22, 25, 28, 30, 31, 32, 33, 34, 35, 36, 37, 38,
          40, 44, 48]
    per_n2 = math.log(1e10) * 4 / math.pi ** 2         # ≈ 9.33
    n_pred = math.sqrt(cap_sweeps / per_n2)            # ≈ 33
    pgs = []
    for N in Ns:
        W = [[0.0] * N for _ in range(N)]
        for i in range(N):
            W[i][i] = 2.0 if i else 1.0
            if i:
                W[i][i - 1] = -1.0
            if i < N - 1:
                W[i][i + 1] = -1.0
        path = os.path.join(runner.tmp, f"bead{N}.lcp")
        write_lcp(path, W, [-1.0] + [0.0] * (N - 1))
        r, rc = runner.run_lcp(path, ["--solver", "pgs"])
        pgs.append((N, int(r["iterations"]), r["status"], rc))
        if r["status"] == "solved":
            if not 0.5 <= int(r["iterations"]) / (per_n2 * N * N) <= 1.2:
                mismatches.append(f"PGS N = {N}: {r['iterations']} sweeps, predicted "
                                  f"{per_n2:.2f} N^2 (the test: within [0.5, 1.2] of it)")
        elif int(r["iterations"]) != cap_sweeps or rc != 1:
            mismatches.append(f"PGS N = {N}: {r['status']} after {r['iterations']} sweeps "
                              f"(exit {rc}): predicted a failure at the cap {cap_sweeps}")
    first_fail = next((N for N, _, st, _ in pgs if st != "solved"), None)
    if first_fail is None or abs(first_fail - n_pred) > 3 or \
            any(st == "solved" for N, _, st, _ in pgs if N > first_fail):
        mismatches.append(f"PGS: first failing N = {first_fail} (and every larger N must fail), "
                          f"predicted N ≈ {n_pred:.1f}")
    log.append("LCP, Lemke on Murty's problem (lcp_solve --solver lemke): n, pivots, status "
               "(q = −(2ⁿ⁺¹ − 2ⁱ)); q = −𝟙: pivots")
    for n, piv, st, cap, pe, ste in murty:
        log.append(f"  {n:<3} {piv:>5} {st:<16} (2^n = {2 ** n}, cap {cap});  q = −1: {pe} {ste}")
    log.append(f"LCP, dense PGS (lcp_solve --solver pgs) on the bead column's W, q = −e₀: N, "
               f"sweeps, sweeps/N², status (predicted {per_n2:.2f} N², cap {cap_sweeps} from "
               f"N ≈ {n_pred:.1f})")
    for N, sw, st, _ in pgs:
        log.append(f"  {N:<3} {sw:>5} {sw / N ** 2:5.2f} {st}")
    log.append(f"  first failing N: {first_fail}")

    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(12.5, 5))
    nn = np.array(ns)
    ax.plot(nn, 2.0 ** nn, "-", color="C1", lw=1.2, label="predicted 2ⁿ pivots")
    ax.plot(nn, [max(8192, 100 * (n + 1)) for n in ns], "--", color="r", lw=1,
            label="default cap max(8192, 100(n + 1))")
    ok = [(n, p) for n, p, st, *_ in murty if st == "solved"]
    bad = [(n, p) for n, p, st, *_ in murty if st != "solved"]
    ax.plot([n for n, _ in ok], [p for _, p in ok], "o", mfc="none", ms=7, color="C0",
            label="measured: solved")
    ax.plot([n for n, _ in bad], [p for _, p in bad], "x", ms=9, color="r",
            label="measured: iteration_limit")
    ax.plot(nn, [m[4] for m in murty], "s", ms=4, color="0.5", label="q = −𝟙 (ties): 2 pivots")
    ax.set_yscale("log", base=2)
    ax.set_xlabel("n")
    ax.set_ylabel("Lemke pivots")
    ax.legend(fontsize=8, loc="center right")
    ax.set_title("Lemke on Murty's problem (qᵢ = −(2ⁿ⁺¹ − 2ⁱ)): predicted 2ⁿ pivots,\n"
                 "solved for n ≤ 13, iteration_limit at the 8192-pivot cap from n = 14")
    ax.grid(True, which="both", alpha=0.3)

    NN = np.arange(2, 49)
    ax2.plot(NN, per_n2 * NN ** 2, "-", color="C1", lw=1.2,
             label=f"predicted ln(1e10)·4N²/π² = {per_n2:.2f} N²")
    ax2.axhline(cap_sweeps, color="r", ls="--", lw=1, label="sweep cap 10⁴")
    ax2.axvline(n_pred, color="C1", ls=":", lw=1, label=f"predicted boundary N ≈ {n_pred:.1f}")
    ok = [(N, s) for N, s, st, _ in pgs if st == "solved"]
    bad = [(N, s, st) for N, s, st, _ in pgs if st != "solved"]
    ax2.plot([N for N, _ in ok], [s for _, s in ok], "o", mfc="none", ms=6, color="C0",
             label="measured: solved")
    ax2.plot([N for N, _, _ in bad], [s for _, s, _ in bad], "x", ms=8, color="r",
             label="measured: failed at the cap (" +
             ", ".join(sorted({st for *_, st in bad})) + ")")
    ax2.set_yscale("log")
    ax2.set_xlabel("N (beads = contacts)")
    ax2.set_ylabel("PGS sweeps")
    ax2.set_title(f"dense PGS, bead column's W (tridiag, W₀₀ = 1/m), q = −e₀: predicted\n"
                  f"≈ {per_n2:.1f} N² sweeps, cap from N ≈ {n_pred:.0f}; "
                  f"measured first failure N = {first_fail}")
    ax2.legend(fontsize=8, loc="lower right")
    ax2.grid(True, which="both", alpha=0.3)
    return save_figure(fig, figures, "stability_lcp.png")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin-dir", default=os.path.join(ROOT, "build", "release", "examples"),
                    help="directory of the example programs (default build/release/examples)")
    ap.add_argument("--figures", default=os.path.join(ROOT, "docs", "figures"),
                    help="output directory of the PNGs (default docs/figures)")
    ap.add_argument("--quiet", action="store_true", help="print only the figures' paths")
    a = ap.parse_args()
    for prog in ("linear_oscillator", "bouncing_ball", "multibody", "lcp_solve"):
        path = os.path.join(a.bin_dir, prog)
        if not (os.path.isfile(path) and os.access(path, os.X_OK)):
            print(f"stability_maps.py: {path}: no such example program (build it first)",
                  file=sys.stderr)
            return 2
    os.makedirs(a.figures, exist_ok=True)
    log, mismatches, paths = [], [], []
    with tempfile.TemporaryDirectory(prefix="stability_maps_") as tmp:
        runner = Runner(a.bin_dir, tmp)
        try:
            paths.append(theta_maps(runner, a.figures, mismatches, log))
            p, _ = explicit_maps(runner, a.figures, mismatches, log)
            paths.append(p)
            paths.append(gamma_maps(runner, a.figures, mismatches, log))
            window_table(runner, log)
            paths.append(window_maps(runner, a.figures, mismatches, log))
            paths.append(adaptive_maps(runner, a.figures, mismatches, log))
            p = event_driven_maps(runner, a.figures, mismatches, log)
            if p is not None:
                paths.append(p)
            paths.append(lcp_maps(runner, a.figures, mismatches, log))
        except RunError as e:
            print(f"stability_maps.py: a run failed: {e}", file=sys.stderr)
            return 1
    if not a.quiet:
        print("\n".join(log))
        print(f"({runner.count} runs)")
    for p in paths:
        print(f"wrote {p}")
    if mismatches:
        print("stability_maps.py: measured values off their predictions:\n  " +
              "\n  ".join(mismatches), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
