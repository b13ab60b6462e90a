#!/usr/bin/env python3
"""Charts and tables of a precision-work sweep (the JSON of bench/precision_work.py).

Per scene: the error of q (L1) against work (force evaluations) and against wall time, one
curve per method, failed runs as red crosses; the empirical orders (error against h for the
constant-step methods, reference slopes 1..7). Writes the PNGs to --figures and a generated
Markdown report (--results) with, per scene and method, the measured order, the work and wall
time needed to reach errors of 1e-3, 1e-6 and 1e-10, and the failed runs; then prints where
the figures are and the report's tables.

    precision_charts.py [--json FILE...] [--figures DIR] [--results FILE] [--quiet]

Defaults: build/release/precision_work/precision_work.json, docs/figures/, docs/results.md
(paths of the source tree). Needs matplotlib (Debian 12: python3-matplotlib 3.6).
"""
import argparse
import collections
import datetime
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after use("Agg"))
from matplotlib.lines import Line2D  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

ERR = "err_q_L1"            # the error the charts and tables are about
TARGETS = [1e-3, 1e-6, 1e-10]
FLOOR = 1e-12               # order fits use the points with error >= FLOOR (round-off ~1e-14)
MIN_FIT_POINTS = 3

FAMILY_STYLE = {
    # family: (colormap, linestyle, title)
    "moreau": ("Blues", "-", "Moreau–Jean, constant h"),
    "adaptive": ("Greens", "--", "adaptive Moreau"),
    "rk-moreau": ("Oranges", "-.", "RK–Moreau (implicit)"),
    "he-rk-moreau": ("Purples", ":", "half-explicit RK–Moreau"),
    "event-driven": ("Greys", "-", "event-driven"),
}
MARKERS = ["o", "s", "^", "v", "D", "P", "*", "h", "<", ">"]
FAIL_STYLE = dict(marker="x", color="red", linestyle="none", markersize=9, markeredgewidth=2)


def num(x):
    return float("nan") if x is None else float(x)


def positive(x):
    return x is not None and math.isfinite(x) and x > 0


def load(paths):
    """Reads one or more sweeps; a run of a later file replaces the same (scene, method,
    parameter) of an earlier one (to add or redo some methods with precision_work.py --only)."""
    data, extra = None, []
    for path in paths:
        with open(path) as fh:
            d = json.load(fh)
        if data is None:
            data = d
            continue
        methods = list(collections.OrderedDict.fromkeys(r["method"] for r in d["runs"]))
        extra.append(dict(d["meta"], methods=methods))
        new = {(r["scene"], r["method"], r["param"]) for r in d["runs"]}
        data["runs"] = [r for r in data["runs"]
                        if (r["scene"], r["method"], r["param"]) not in new] + d["runs"]
        data["meta"]["event_driven"] = (data["meta"].get("event_driven")
                                        or d["meta"].get("event_driven"))
    data["meta"]["later_sweeps"] = extra
    scenes = collections.OrderedDict()
    for s in data["meta"]["scenes"]:
        scenes[s["key"]] = {"title": s["title"], "methods": collections.OrderedDict()}
    for r in data["runs"]:
        for k in ("err_q_L1", "err_q_inf", "err_v_L1", "err_q_hausdorff", "wall_s",
                  "force_evaluations", "param"):
            r[k] = num(r.get(k))
        sc = scenes.setdefault(r["scene"], {"title": r["scene"],
                                            "methods": collections.OrderedDict()})
        m = sc["methods"].setdefault(r["method"], {"family": r["family"],
                                                   "param_name": r["param_name"], "runs": []})
        m["runs"].append(r)
    for sc in scenes.values():
        for m in sc["methods"].values():
            m["runs"].sort(key=lambda r: -r["param"])  # coarse to fine
    return data["meta"], scenes


def styles(methods):
    """Consistent colour per family (shades within it), marker per method."""
    by_family = collections.OrderedDict()
    for name, m in methods.items():
        by_family.setdefault(m["family"], []).append(name)
    out = {}
    for fam, names in by_family.items():
        cmap_name, ls, _ = FAMILY_STYLE.get(fam, ("Greys", "-", fam))
        cmap = plt.get_cmap(cmap_name)
        for i, name in enumerate(names):
            shade = 0.9 if len(names) == 1 else 0.45 + 0.5 * i / (len(names) - 1)
            if fam == "event-driven":
                shade = 1.0 - 0.35 * i
            out[name] = dict(color=cmap(shade), linestyle=ls, marker=MARKERS[i % len(MARKERS)],
                             markersize=5, linewidth=1.4 if fam != "event-driven" else 2.2)
    return out


def ok(r):
    return r["status"] == "success"


def fit_order(m):
    """Least-squares slope of log(err) against log(h) (or log(tol)) over the successful points
    with err >= FLOOR. Returns (slope or None, the points used)."""
    pts = [(r["param"], r[ERR]) for r in m["runs"]
           if ok(r) and positive(r["param"]) and positive(r[ERR]) and r[ERR] >= FLOOR]
    if len(pts) < MIN_FIT_POINTS:
        return None, pts
    xs = [math.log(p) for p, _ in pts]
    ys = [math.log(e) for _, e in pts]
    n = len(pts)
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    if sxx == 0:
        return None, pts
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx, pts


def reach(m, xkey, target):
    """Cost (xkey) at which the method's error first reaches `target`, interpolated log-log
    between consecutive successful sweep points sorted by cost. Returns (kind, value):
    kind "=" interpolated, "<=" already at the cheapest point, None not reached."""
    pts = sorted((r[xkey], r[ERR]) for r in m["runs"]
                 if ok(r) and positive(r[xkey]) and r[ERR] is not None and math.isfinite(r[ERR]))
    if not pts:
        return None, None
    if pts[0][1] <= target:
        return "<=", pts[0][0]
    for (x0, e0), (x1, e1) in zip(pts, pts[1:]):
        if e0 > target >= e1:
            if e1 <= 0 or x1 == x0:
                return "=", x1
            s = (math.log(target) - math.log(e0)) / (math.log(e1) - math.log(e0))
            return "=", math.exp(math.log(x0) + s * (math.log(x1) - math.log(x0)))
    return None, None


def fmt_param(pname, p):
    if pname == "h":
        k = -math.log2(p)
        if abs(k - round(k)) < 1e-9:
            return f"2^-{int(round(k))}"
        return f"{p:.3g}"
    return f"{p:.0e}"


def fmt_work(kind, x):
    if kind is None:
        return "not reached"
    s = f"{x:,.0f}" if x >= 100 else f"{x:.3g}"
    return ("≤ " if kind == "<=" else "") + s


def fmt_time(kind, x):
    if kind is None:
        return "not reached"
    if x < 1e-3:
        s = f"{x * 1e6:.3g} µs"
    elif x < 1:
        s = f"{x * 1e3:.3g} ms"
    else:
        s = f"{x:.3g} s"
    return ("≤ " if kind == "<=" else "") + s


def failures(m):
    by_status = collections.OrderedDict()
    for r in m["runs"]:
        if not ok(r):
            by_status.setdefault(r["status"], []).append(fmt_param(m["param_name"], r["param"]))
    return "; ".join(f"{st} at {m['param_name']} = {', '.join(ps)}"
                     for st, ps in by_status.items())


def scene_T(meta, scene_key):
    """The horizon of a scene: meta["T"] per scene (a single number in older sweeps)."""
    T = meta.get("T", 5.0)
    return T.get(scene_key, 5.0) if isinstance(T, dict) else T


def precision_chart(scene_key, scene, xkey, xlabel, path, meta):
    st = styles(scene["methods"])
    fig, ax = plt.subplots(figsize=(11.5, 7))
    handles = []
    n_fail = n_fail_unplotted = 0
    bad_pts, good_err = [], []
    for name, m in scene["methods"].items():
        good = [(r[xkey], r[ERR]) for r in m["runs"]
                if ok(r) and positive(r[xkey]) and positive(r[ERR])]
        # Successful points joined in sweep order (coarse to fine).
        if good:
            (line,) = ax.plot([p[0] for p in good], [p[1] for p in good], label=name,
                              **st[name])
            handles.append(line)
        bad = [r for r in m["runs"] if not ok(r)]
        n_fail += len(bad)
        pts = [(r[xkey], r[ERR]) for r in bad if positive(r[xkey]) and positive(r[ERR])]
        n_fail_unplotted += len(bad) - len(pts)
        bad_pts += pts
        good_err += [g[1] for g in good]
    # The axes span the successful runs; a failed run's error (measured on the part of the
    # trajectory it computed) outside that span is drawn on the frame.
    if good_err:
        ylo, yhi = min(good_err) / 3, max(good_err) * 3
        ax.set_ylim(ylo, yhi)
        clamped = sum(1 for _, e in bad_pts if not ylo <= e <= yhi)
        bad_pts = [(x, min(max(e, ylo), yhi)) for x, e in bad_pts]
    else:
        clamped = 0
    if bad_pts:
        ax.plot([p[0] for p in bad_pts], [p[1] for p in bad_pts], zorder=5, clip_on=False,
                **FAIL_STYLE)
    for t in TARGETS:
        ax.axhline(t, color="0.6", linewidth=0.8, linestyle=(0, (1, 3)), zorder=0)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("error of q, L1 norm over [0, T]")
    ax.set_title(f"{scene['title']}: precision against "
                 f"{'work' if xkey == 'force_evaluations' else 'wall time'}"
                 f" (T = {scene_T(meta, scene_key):g})")
    ax.grid(True, which="major", color="0.85", linewidth=0.6)
    label = f"failed run (status ≠ success): {n_fail}"
    if clamped:
        label += f"\n({clamped} with an error outside the frame drawn on it)"
    if n_fail_unplotted:
        label += f"\n({n_fail_unplotted} without a finite error or cost not drawn)"
    handles.append(Line2D([], [], label=label, **FAIL_STYLE))
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7.5,
              frameon=False)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


ORDER_PANELS = [("moreau", "Moreau–Jean"), ("rk-moreau", "RK–Moreau (implicit)"),
                ("he-rk-moreau", "half-explicit RK–Moreau")]


def order_chart(scene_key, scene, path):
    st = styles(scene["methods"])
    fams = [(f, t) for f, t in ORDER_PANELS
            if any(m["family"] == f and m["param_name"] == "h"
                   for m in scene["methods"].values())]
    others = [m for m in scene["methods"].values()
              if m["param_name"] == "h" and m["family"] not in dict(ORDER_PANELS)]
    if others:
        fams.append(("__other__", "other constant-step methods"))
    if not fams:
        return False
    fig, axes = plt.subplots(1, len(fams), figsize=(5.2 * len(fams), 6.6), squeeze=False)
    for ax, (fam, title) in zip(axes[0], fams):
        hs_all, es_all = [], []
        for name, m in scene["methods"].items():
            if m["param_name"] != "h":
                continue
            if (fam == "__other__") != (m["family"] not in dict(ORDER_PANELS)):
                continue
            if fam != "__other__" and m["family"] != fam:
                continue
            good = [(r["param"], r[ERR]) for r in m["runs"] if ok(r) and positive(r[ERR])]
            p, _ = fit_order(m)
            lab = name + (f"  (order {p:.2f})" if p is not None else "")
            if good:
                ax.plot([g[0] for g in good], [g[1] for g in good], label=lab, **st[name])
                hs_all += [g[0] for g in good]
                es_all += [g[1] for g in good]
            bad = [(r["param"], r[ERR]) for r in m["runs"] if not ok(r) and positive(r[ERR])]
            if bad:
                ax.plot([b[0] for b in bad], [b[1] for b in bad], zorder=5, **FAIL_STYLE)
        ax.set_xscale("log", base=2)
        ax.set_yscale("log")
        if hs_all:
            hmax, hmin = max(hs_all), min(hs_all)
            ylo = max(min(es_all) / 3, 1e-17)
            yhi = max(es_all) * 3
            e0 = max(es_all)
            for q in range(1, 8):
                hh = [hmax * 2.0 ** (-i / 4) for i in range(0, int(4 * math.log2(hmax / hmin)) + 1)]
                ee = [e0 * (h / hmax) ** q for h in hh]
                keep = [(h, e) for h, e in zip(hh, ee) if e >= ylo]
                if len(keep) < 2:
                    continue
                ax.plot([k[0] for k in keep], [k[1] for k in keep], color="0.55",
                        linewidth=0.7, linestyle=(0, (4, 3)), zorder=0)
                ax.annotate(f"p={q}", keep[-1], fontsize=7, color="0.35",
                            xytext=(-2, 2), textcoords="offset points", ha="right")
            ax.set_ylim(ylo, yhi)
            ax.axhspan(ylo, FLOOR, color="0.93", zorder=-1)
        ax.set_xlabel("step size h")
        ax.set_ylabel("error of q, L1 norm")
        ax.set_title(title, fontsize=10)
        ax.grid(True, which="major", color="0.88", linewidth=0.6)
        ax.legend(fontsize=7.5, loc="upper center", bbox_to_anchor=(0.5, -0.13), frameon=False)
    fig.suptitle(f"{scene['title']}: empirical orders (grey dashed: slopes 1–7; "
                 f"shaded: below {FLOOR:.0e}, left out of the fits)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def fit_points_text(m, pts):
    if not pts:
        return "none above the floor"
    ps = sorted((p for p, _ in pts), reverse=True)
    name = m["param_name"]
    return f"{name} = {fmt_param(name, ps[0])} … {fmt_param(name, ps[-1])} ({len(ps)} pts)"


def scene_table(scene):
    head = ("| method | order (q L1) | fit over | force evaluations to 1e-3 | to 1e-6 | to 1e-10 "
            "| wall time to 1e-3 | to 1e-6 | to 1e-10 | failed runs |")
    lines = [head, "|" + "---|" * 10]
    best = {}
    for name, m in scene["methods"].items():
        p, pts = fit_order(m)
        order = "n/a" if p is None else f"{p:.2f}"
        if m["param_name"] == "tol" and p is not None:
            order += " (vs tol)"
        cells = [name, order, fit_points_text(m, pts)]
        for xkey, f in (("force_evaluations", fmt_work), ("wall_s", fmt_time)):
            for t in TARGETS:
                kind, x = reach(m, xkey, t)
                cells.append(f(kind, x))
                if kind is not None:
                    cur = best.get((xkey, t))
                    if cur is None or x < cur[1]:
                        best[(xkey, t)] = (name, x, kind)
        cells.append(failures(m) or "—")
        lines.append("| " + " | ".join(cells) + " |")
    summary = []
    for t in TARGETS:
        w = best.get(("force_evaluations", t))
        tm = best.get(("wall_s", t))
        if w is None:
            summary.append(f"- error {t:.0e}: reached by no method.")
            continue
        summary.append(f"- error {t:.0e}: least work **{w[0]}** ({fmt_work(w[2], w[1])} force "
                       f"evaluations); least wall time **{tm[0]}** ({fmt_time(tm[2], tm[1])}).")
    return lines, summary


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", nargs="+",
                    default=[os.path.join(ROOT, "build", "release", "precision_work",
                                          "precision_work.json")],
                    help="the sweep(s); runs of a later file replace those of an earlier one")
    ap.add_argument("--figures", default=os.path.join(ROOT, "docs", "figures"),
                    help="directory of the PNG files (default docs/figures)")
    ap.add_argument("--results", default=os.path.join(ROOT, "docs", "results.md"),
                    help="the generated Markdown report (default docs/results.md)")
    ap.add_argument("--quiet", action="store_true", help="do not print the tables")
    a = ap.parse_args()
    meta, scenes = load(a.json)
    os.makedirs(a.figures, exist_ok=True)
    results_dir = os.path.dirname(os.path.abspath(a.results))
    os.makedirs(results_dir, exist_ok=True)

    figures = collections.OrderedDict()
    for key, sc in scenes.items():
        if not sc["methods"]:
            continue
        figs = []
        p = os.path.join(a.figures, f"precision_work_{key}.png")
        precision_chart(key, sc, "force_evaluations", "work: force evaluations", p, meta)
        figs.append(("error against work", p))
        p = os.path.join(a.figures, f"precision_time_{key}.png")
        precision_chart(key, sc, "wall_s", "wall time of the integration [s]", p, meta)
        figs.append(("error against wall time", p))
        p = os.path.join(a.figures, f"order_{key}.png")
        if order_chart(key, sc, p):
            figs.append(("empirical orders", p))
        figures[key] = figs

    m = meta.get("machine", {})
    cpu = m.get("Model name", "unknown CPU")
    hv = f", {m['Hypervisor vendor']} guest" if m.get("Hypervisor vendor") else ""
    ed_grid = ""
    if meta.get("event_driven"):
        ed_grid = ("; the event-driven runs (SUNDIALS CVODE with root finding on the gaps) "
                   "write their solution on an output grid of spacing "
                   f"{fmt_param('h', meta.get('event_driven_grid', 2.0**-10))}, where the "
                   "errors are measured")
    now = datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")
    out = ["# Precision–work results", "",
           f"_Generated by `bench/precision_charts.py` on {now} from the sweep of "
           f"`bench/precision_work.py` run {meta.get('date', '?')} on {cpu}{hv}, "
           f"nproc = {m.get('nproc', '?')}, {meta.get('jobs', '?')} concurrent runs, "
           f"{meta.get('sweep_seconds', '?')} s"
           f"{' (quick sweep: 3 points per method)' if meta.get('quick') else ''}"
           + "".join(f"; the runs of {', '.join(x['methods'])} come from a later sweep "
                     f"({x.get('date', '?')}, {x.get('sweep_seconds', '?')} s)"
                     for x in meta.get("later_sweeps", []))
           + ". Do not edit: rerun `cmake --workflow --preset main`._", "",
           "Every number below comes from the example programs' summary lines "
           "(`bouncing_ball`, `linear_oscillator`: T = 5, against the exact solutions"
           + (f"; `multibody`: the double pendulum against a wall (T = 2) and the column of "
              f"five balls (T = 3), against a reference run, Radau IIA 5's hybrid at h = "
              f"{fmt_param('h', meta['reference_h'])} (`multibody --reference`, on each run's "
              f"grid: {fmt_param('h', meta['reference_h'])} ≤ h ≤ "
              f"{fmt_param('h', meta.get('reference_h_max', 0.125))}, coarser grids sampling "
              "the column only at rest; no adaptive runs; the reference is checked "
              "against a second method family and the event-driven integrator in "
              "tests/scenes/scene_order_test.cpp and tests/sundials, docs/rk_moreau.md)"
              if meta.get("reference_h") else "") + "). "
           "Error = L1 norm of the error of q on the grid. Constant-step methods are swept "
           "over h = 2⁻ᵏ, the adaptive (and event-driven) ones over tol = atol = rtol = 10⁻ᵏ "
           f"(adaptive Moreau starts from h₀ = {fmt_param('h', meta.get('adaptive_h0', 2.0**-10))}"
           f"{ed_grid}). "
           "RK–Moreau runs use the examples' defaults "
           "(window constant C = 1, θ = 1/2 in the critical steps); Moreau–Jean uses γ = 1/2.",
           "",
           f"- **order**: least-squares slope of log(error) against log(h) (against log(tol) "
           f"for the adaptive methods, marked *vs tol*) over the successful runs with error "
           f"≥ {FLOOR:.0e} (the round-off floor of these runs is about 1e-14); *fit over* "
           f"gives those points; n/a with fewer than {MIN_FIT_POINTS}.",
           "- **work / wall time to 1e-3, 1e-6, 1e-10**: force evaluations (and wall time of "
           "the integration alone) at which the method's error first reaches the target, "
           "interpolated log–log between consecutive successful sweep points sorted by cost; "
           "≤ when the cheapest point is already below the target; *not reached* within the "
           "sweep.",
           f"- **wall time**: {meta.get('wall_time', 'the examples wall_s')}.",
           "- **failed runs**: runs whose status is not `success` (kept in the sweep, drawn as "
           "red crosses).", ""]
    # The sweep of each method, from the data (the same in every scene with an exact solution;
    # the multibody scenes keep the steps on their reference's grid).
    sweeps = collections.OrderedDict()
    exact = [sc for key, sc in scenes.items()
             if not any(s.get("key") == key and s.get("reference")
                        for s in meta.get("scenes", []))]
    for sc in exact or scenes.values():
        for name, m in sc["methods"].items():
            if name not in sweeps:
                ps = [r["param"] for r in m["runs"]]
                sweeps[name] = (f"{m['param_name']} = {fmt_param(m['param_name'], max(ps))} … "
                                f"{fmt_param(m['param_name'], min(ps))} ({len(ps)} runs)")
    groups = collections.OrderedDict()
    for name, text in sweeps.items():
        groups.setdefault(text, []).append(name)
    out += ["Sweeps (per scene): " + "; ".join(f"{', '.join(names)}: {text}"
                                               for text, names in groups.items()) + ".", ""]
    if not meta.get("event_driven"):
        out += ["The examples of this build have no `--integrator event-driven`: no "
                "event-driven curve.", ""]
    tables_text = []
    for key, sc in scenes.items():
        if not sc["methods"]:
            continue
        lines, summary = scene_table(sc)
        section = [f"## {sc['title']}", ""] + lines + [""] + summary + [""]
        out += section
        tables_text += section
        for title, p in figures.get(key, []):
            rel = os.path.relpath(os.path.abspath(p), results_dir)
            out += [f"![{sc['title']}: {title}]({rel})", ""]
    with open(a.results, "w") as fh:
        fh.write("\n".join(out).rstrip() + "\n")

    if not a.quiet:
        print("\n".join(tables_text))
    print("precision_charts.py: figures:")
    for figs in figures.values():
        for _, p in figs:
            print(f"  {p}")
    print(f"precision_charts.py: results: {a.results}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
