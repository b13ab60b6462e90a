#!/usr/bin/env python3
"""Stability maps of the smooth phases (docs/stability.md), measured with the example programs.

Runs the already-built examples (linear_oscillator, bouncing_ball, multibody) and draws, each
measured point on its predicted curve:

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

Also prints a table of the window constant C on the ball and on the 5-ball column (windows,
errors, penetration). Every run must succeed and every measured energy factor must match its
formula to 1e-6 (relative); otherwise the script exits 1 (2 when a program is missing).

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
    fig.tight_layout()
    path = os.path.join(figures, "stability_theta.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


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
    fig.tight_layout()
    path = os.path.join(figures, "stability_explicit.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path, limits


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
    fig.tight_layout()
    path = os.path.join(figures, "stability_gamma.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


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


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin-dir", default=os.path.join(ROOT, "build", "release", "examples"),
                    help="directory of the example programs (default build/release/examples)")
    ap.add_argument("--figures", default=os.path.join(ROOT, "docs", "figures"),
                    help="output directory of the PNGs (default docs/figures)")
    ap.add_argument("--quiet", action="store_true", help="print only the figures' paths")
    a = ap.parse_args()
    for prog in ("linear_oscillator", "bouncing_ball", "multibody"):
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
