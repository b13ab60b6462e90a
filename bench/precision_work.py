#!/usr/bin/env python3
"""Precision-work sweep: every integrator of the examples on the three academic scenes and two
multibody scenes, over step sizes (constant-step methods) or tolerances (adaptive and
event-driven methods).

Drives the example programs (bouncing_ball, linear_oscillator, multibody) through their
documented command line and parses their one-line `key=value` summary, so every number is what
a user running the examples gets. Per run it records the method, scene, parameter (h or tol),
status and exit code, the errors of q (L1, uniform, Hausdorff) and v (L1, uniform, Hausdorff)
against the exact solution, force evaluations, LCP solves, steps, and the wall time of the
integration (the examples' `wall_s`, median of 3 repeats for runs under 1 s of process time, 1
repeat above). Failed runs are kept with their status. Standard library only.

The multibody scenes (the double pendulum against a wall, the column of five balls) have no
exact solution: the sweep first writes a reference run (Radau IIA 5's hybrid at h = 2^-14,
`multibody --csv`, checked in tests/scenes/scene_order_test.cpp against a second method family
and the event-driven integrator), and each run measures itself against it (`multibody
--reference`, on the run's grid). So their runs are on the reference's grid, 2^-14 ≤ h ≤ 2^-3
(coarser grids sample the column only at rest), and there are no adaptive Moreau runs (no
grid).

    precision_work.py [--bin-dir DIR] [--out DIR] [--quick] [--jobs N] [--repeats N]
                      [--only REGEX] [--timeout S]

Writes DIR/precision_work.csv and DIR/precision_work.json (default DIR:
build/release/precision_work/ of the source tree). --quick: 3 points per method, 1 repeat (the
CTest smoke run). Exit status 0 when the sweep ran (failed runs included), 2 on bad usage or
missing example programs.
"""
import argparse
import concurrent.futures
import datetime
import json
import math
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import threading
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

SCENES = [
    # key, title, program, extra arguments, T, measured against a reference run
    ("ball", "bouncing ball", "bouncing_ball", [], 5.0, False),
    ("oscillator", "impacting oscillator (f = 0)", "linear_oscillator", [], 5.0, False),
    ("loaded_oscillator", "loaded oscillator (f = -1)", "linear_oscillator", ["--f", "-1"], 5.0,
     False),
    ("pendulum", "double pendulum against a wall (against a reference run)", "multibody",
     ["--scene", "double-pendulum"], 2.0, True),
    ("column", "column of five balls (against a reference run)", "multibody",
     ["--scene", "column"], 3.0, True),
]

# The reference run of the multibody scenes: Radau IIA 5's hybrid at h = 2^-REFERENCE_K. Their
# runs take h in [2^-REFERENCE_K, 2^-3]: the errors are measured on each run's grid, and a
# coarser grid samples the column only after t ≈ 0.4, where it rests (round-off errors, whatever
# the method did in between).
REFERENCE_K = 14
REFERENCE_H_MAX = 2.0 ** -3
REFERENCE_ARGS = ["--integrator", "rk-moreau", "--tableau", "radau5"]

# Result fields copied from the summary line (numbers), in the CSV's column order.
NUM_FIELDS = ["err_q_L1", "err_q_inf", "err_v_L1", "err_v_inf", "err_q_hausdorff",
              "err_v_hausdorff", "force_evaluations", "lcp_solves", "steps", "newton_iterations"]
COUNT_FIELDS = {"force_evaluations", "lcp_solves", "steps", "newton_iterations"}
CSV_FIELDS = (["method", "family", "scene", "param_name", "param", "status", "exit_code"]
              + NUM_FIELDS + ["wall_s", "wall_s_repeats", "process_s", "repeats", "command"])

RUN_TIMEOUT_S = 120.0   # a run longer than this is killed and kept with status "timeout"
ADAPTIVE_H0 = 2.0 ** -10  # initial step of the adaptive runs
EVENT_DRIVEN_GRID = 2.0 ** -10  # output grid of the event-driven runs (errors measured on it)
SLOW_RUN_S = 1.0        # a run whose process takes longer than this is not repeated


def h_points(kmin, kmax):
    return [2.0 ** -k for k in range(kmin, kmax + 1)]


def tol_points(emin, emax):
    return [10.0 ** -e for e in range(emin, emax + 1)]


def methods(help_text, on_reference=False):
    """The method table: (label, family, integrator args, param name, full sweep).

    help_text: the examples' --help output, to detect the optional integrators and flags.
    on_reference: a scene measured against a reference run: steps on its grid, 2^-REFERENCE_K
    ≤ h ≤ REFERENCE_H_MAX, no adaptive Moreau."""
    m = method_table(help_text)
    if not on_reference:
        return m
    return [(label, family, args, pname,
             [p for p in points
              if pname != "h" or 2.0 ** -REFERENCE_K <= p <= REFERENCE_H_MAX])
            for label, family, args, pname, points in m if family != "adaptive"]


def method_table(help_text):
    m = []
    moreau_h = h_points(4, 16)   # 2^-4 .. 2^-16: the finest runs dominate the sweep's time
    m.append(("moreau θ=1/2", "moreau", ["--integrator", "moreau", "--theta", "0.5",
                                          "--gamma", "0.5"], "h", moreau_h))
    m.append(("moreau θ=1", "moreau", ["--integrator", "moreau", "--theta", "1",
                                        "--gamma", "0.5"], "h", moreau_h))
    m.append(("moreau-projected θ=1/2", "moreau", ["--integrator", "moreau-projected",
                                                    "--theta", "0.5", "--gamma", "0.5"],
              "h", moreau_h))
    tols = tol_points(1, 12)
    adaptive = [("adaptive-moreau (guarded)", "adaptive-moreau"),
                ("adaptive-moreau-paper", "adaptive-moreau-paper")]
    p_flag = detect_p_flag(help_text)
    for label, integ in adaptive:
        m.append((label + (" p=0" if p_flag else ""), "adaptive",
                  ["--integrator", integ] + ([p_flag, "0"] if p_flag else []), "tol", tols))
        if p_flag:
            m.append((label + " p=1", "adaptive", ["--integrator", integ, p_flag, "1"],
                      "tol", tols))
    # RK–Moreau: the error of the high-order tableaux reaches the round-off floor (~1e-14)
    # near h = 2^-7, so they get fewer, coarser points.
    rk_h = {"radau3": h_points(1, 12), "radau5": h_points(1, 10), "lobatto2": h_points(1, 12),
            "lobatto4": h_points(1, 11), "lobatto6": h_points(1, 10)}
    for tab, hs in rk_h.items():
        m.append(("rk-moreau " + tab, "rk-moreau",
                  ["--integrator", "rk-moreau", "--tableau", tab], "h", hs))
    he_h = {"euler": h_points(4, 16), "heun": h_points(1, 13), "kutta3": h_points(1, 12),
            "rk4": h_points(1, 10), "dopri5": h_points(1, 10)}
    for tab, hs in he_h.items():
        m.append(("he-rk-moreau " + tab, "he-rk-moreau",
                  ["--integrator", "he-rk-moreau", "--tableau", tab], "h", hs))
    if has_event_driven(help_text):
        # Without the rest heuristic CVODE stops at an accumulation of impacts (ball, loaded
        # oscillator): those runs fail and are kept; with it the contact closes and the run goes on.
        m.append(("event-driven", "event-driven", ["--integrator", "event-driven"], "tol",
                  tol_points(2, 12)))
        if re.search(r"--rest-heuristic\b", help_text):
            m.append(("event-driven + rest heuristic", "event-driven",
                      ["--integrator", "event-driven", "--rest-heuristic"], "tol",
                      tol_points(2, 12)))
    return m


def has_event_driven(help_text):
    return re.search(r"\bevent-driven\b", help_text) is not None


def detect_p_flag(help_text):
    """The adaptive integrators' local-order flag, when the examples expose one (p = 0 / 1)."""
    for flag in ("--p", "--order", "--estimate-order", "--error-order"):
        if re.search(r"(^|[\s,])" + re.escape(flag) + r"\b(?!-)", help_text):
            return flag
    return None


def quick_points(points):
    """3 points of a sweep, the coarsest ones spaced by two (cheap, also under ASan)."""
    picked = points[0:6:2]
    return picked if len(picked) == 3 else points[:3]


def parse_summary(stdout):
    for line in reversed(stdout.strip().splitlines()):
        if "status=" in line and "=" in line:
            try:
                return dict(kv.split("=", 1) for kv in line.split())
            except ValueError:
                continue
    return None


def to_number(s):
    try:
        return float(s)
    except (TypeError, ValueError):
        return float("nan")


def run_once(cmd):
    start = time.perf_counter()
    try:
        out = subprocess.run(cmd, check=False, capture_output=True, text=True,
                             timeout=RUN_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        return None, "timeout", time.perf_counter() - start, ""
    elapsed = time.perf_counter() - start
    return out, out.returncode, elapsed, out.stderr


def execute(job, repeats):
    """Runs one sweep point (repeats for timing), returns its record."""
    cmd = job["command_list"]
    out, rc, elapsed, stderr = run_once(cmd)
    rec = {k: job[k] for k in ("method", "family", "scene", "param_name", "param")}
    rec["command"] = " ".join(os.path.basename(cmd[0]) if i == 0 else c
                              for i, c in enumerate(cmd))
    rec["exit_code"] = rc if isinstance(rc, int) else None
    summary = parse_summary(out.stdout) if out is not None else None
    if summary is None:
        if rc == "timeout":
            status = "timeout"
        elif isinstance(rc, int) and rc < 0:
            status = f"signal {-rc}"
        else:
            status = f"exit {rc} (no summary)"
        rec["status"] = status
        for f in NUM_FIELDS:
            rec[f] = float("nan")
        rec.update(wall_s=float("nan"), wall_s_repeats=[], process_s=round(elapsed, 4), repeats=1,
                   summary={}, stderr=stderr.strip()[-500:])
        return rec
    status = summary.get("status", "?")
    if rc not in (0, 1):
        status = f"{status} (exit {rc})"
    rec["status"] = status
    for f in NUM_FIELDS:
        rec[f] = to_number(summary.get(f))
        if f in COUNT_FIELDS and math.isfinite(rec[f]):
            rec[f] = int(rec[f])
    walls = [to_number(summary.get("wall_s"))]
    procs = [elapsed]
    n = 1 if elapsed > SLOW_RUN_S else repeats
    for _ in range(n - 1):
        o2, rc2, el2, _ = run_once(cmd)
        s2 = parse_summary(o2.stdout) if o2 is not None else None
        if s2 is None:
            break
        walls.append(to_number(s2.get("wall_s")))
        procs.append(el2)
    rec["wall_s"] = statistics.median(walls)
    rec["wall_s_repeats"] = walls
    rec["process_s"] = round(statistics.median(procs), 4)
    rec["repeats"] = len(walls)
    rec["summary"] = summary
    if stderr.strip():
        rec["stderr"] = stderr.strip()[-500:]
    return rec


def skipped(job):
    rec = {k: job[k] for k in ("method", "family", "scene", "param_name", "param")}
    rec.update(status="skipped (a coarser run timed out)", exit_code=None, wall_s=float("nan"),
               wall_s_repeats=[], process_s=float("nan"), repeats=0, summary={},
               command=" ".join([os.path.basename(job["command_list"][0])]
                                + job["command_list"][1:]))
    for f in NUM_FIELDS:
        rec[f] = float("nan")
    return rec


def machine():
    info = {"nproc": os.cpu_count(), "platform": platform.platform()}
    try:
        info["nproc"] = int(subprocess.run(["nproc"], capture_output=True, text=True,
                                           check=True).stdout.strip())
    except (OSError, subprocess.CalledProcessError, ValueError):
        pass
    try:
        lscpu = subprocess.run(["lscpu"], capture_output=True, text=True, check=True).stdout
        for line in lscpu.splitlines():
            key, _, val = line.partition(":")
            if key.strip() in ("Model name", "CPU(s)", "Hypervisor vendor"):
                info[key.strip()] = val.strip()
    except (OSError, subprocess.CalledProcessError):
        pass
    return info


def fmt(x):
    if isinstance(x, float):
        return "" if math.isnan(x) else repr(x)
    if isinstance(x, list):
        return ";".join(fmt(v) for v in x)
    return "" if x is None else str(x)


def main():
    global RUN_TIMEOUT_S
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin-dir", default=os.path.join(ROOT, "build", "release", "examples"),
                    help="directory of the example programs (default build/release/examples)")
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "release", "precision_work"),
                    help="output directory for precision_work.{csv,json}")
    ap.add_argument("--quick", action="store_true",
                    help="small sweep: 3 points per method, 1 repeat (CTest)")
    ap.add_argument("--jobs", type=int, default=2, help="concurrent runs, 1 or 2 (default 2)")
    ap.add_argument("--repeats", type=int, default=None,
                    help="timing repeats of runs under 1 s (default 3, 1 with --quick)")
    ap.add_argument("--only", default=None, help="keep only methods matching this regex")
    ap.add_argument("--timeout", type=float, default=RUN_TIMEOUT_S,
                    help=f"seconds before a run is killed (default {RUN_TIMEOUT_S:g}); the "
                         "method's finer runs are then skipped")
    a = ap.parse_args()
    RUN_TIMEOUT_S = a.timeout
    if not 1 <= a.jobs <= 2:
        ap.error("--jobs must be 1 or 2 (the machine is shared)")
    repeats = a.repeats if a.repeats is not None else (1 if a.quick else 3)
    if repeats < 1:
        ap.error("--repeats must be >= 1")

    programs = {}
    helps = {}
    for _, _, prog, _, _, _ in SCENES:
        path = os.path.join(a.bin_dir, prog)
        if not (os.path.isfile(path) and os.access(path, os.X_OK)):
            print(f"precision_work.py: {path}: no such example program (build it first)",
                  file=sys.stderr)
            return 2
        programs[prog] = path
        helps[prog] = subprocess.run([path, "--help"], capture_output=True, text=True).stdout

    os.makedirs(a.out, exist_ok=True)
    references = {}
    for scene, _, prog, extra, T, on_reference in SCENES:
        if not on_reference:
            continue
        path = os.path.join(a.out, f"reference_{scene}.csv")
        cmd = ([programs[prog]] + REFERENCE_ARGS + ["--h", repr(2.0 ** -REFERENCE_K),
               "--T", repr(T), "--csv", path] + extra)
        out, rc, elapsed, stderr = run_once(cmd)
        if rc != 0:
            print(f"precision_work.py: the reference run of {scene} failed ({rc}): "
                  f"{' '.join(cmd)}\n{stderr}", file=sys.stderr)
            return 1
        references[scene] = {"csv": path, "seconds": round(elapsed, 2),
                             "command": " ".join([prog] + cmd[1:])}

    jobs = []
    for scene, _, prog, extra, T, on_reference in SCENES:
        for label, family, args, pname, points in methods(helps[prog], on_reference):
            if a.only and not re.search(a.only, label):
                continue
            pts = quick_points(points) if a.quick else points
            for p in pts:
                if pname == "h":
                    pargs = ["--h", repr(p)]
                else:
                    pargs = ["--atol", repr(p), "--rtol", repr(p)]
                    if family == "adaptive":
                        pargs += ["--h", repr(ADAPTIVE_H0)]
                    elif family == "event-driven":
                        pargs += ["--h", repr(EVENT_DRIVEN_GRID)]
                ref = ["--reference", references[scene]["csv"]] if on_reference else []
                jobs.append({"method": label, "family": family, "scene": scene,
                             "param_name": pname, "param": p,
                             "command_list": [programs[prog]] + args + pargs
                             + ["--T", repr(T)] + extra + ref})
    # Coarse to fine within each method, so that once a run times out the method's finer
    # (longer) runs can be skipped instead of each waiting for the timeout.
    order = list(range(len(jobs)))
    timed_out = set()
    started = time.time()
    start_date = datetime.datetime.now(datetime.timezone.utc)
    print(f"precision_work.py: {len(jobs)} runs, {a.jobs} at a time, "
          f"{'quick' if a.quick else 'full'} sweep", flush=True)
    results = [None] * len(jobs)
    lock = threading.Lock()
    done = [0]

    def work(i):
        key = (jobs[i]["scene"], jobs[i]["method"])
        with lock:
            skip = key in timed_out
        rec = skipped(jobs[i]) if skip else execute(jobs[i], repeats)
        with lock:
            if rec["status"] == "timeout":
                timed_out.add(key)
            done[0] += 1
            if rec["status"] != "success":
                print(f"  [{done[0]}/{len(jobs)}] {rec['scene']} {rec['method']} "
                      f"{rec['param_name']}={rec['param']:g}: {rec['status']}", flush=True)
            elif done[0] % 50 == 0:
                print(f"  [{done[0]}/{len(jobs)}] {time.time() - started:.0f} s", flush=True)
        return i, rec

    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        for i, rec in pool.map(work, order):
            results[i] = rec
    elapsed = time.time() - started

    csv_path = os.path.join(a.out, "precision_work.csv")
    with open(csv_path, "w") as fh:
        fh.write(",".join(CSV_FIELDS) + "\n")
        for r in results:
            row = []
            for k in CSV_FIELDS:
                v = fmt(r.get(k))
                if "," in v or '"' in v:
                    v = '"' + v.replace('"', '""') + '"'
                row.append(v)
            fh.write(",".join(row) + "\n")

    def clean(x):  # JSON has no nan: null
        if isinstance(x, float) and (math.isnan(x) or math.isinf(x)):
            return None
        if isinstance(x, list):
            return [clean(v) for v in x]
        if isinstance(x, dict):
            return {k: clean(v) for k, v in x.items()}
        return x

    meta = {
        "generator": "bench/precision_work.py",
        "date": start_date.isoformat(timespec="seconds"),
        "machine": machine(),
        "bin_dir": os.path.abspath(a.bin_dir),
        "quick": a.quick,
        "jobs": a.jobs,
        "repeats": repeats,
        "sweep_seconds": round(elapsed, 1),
        "T": {k: T for k, _, _, _, T, _ in SCENES},
        "reference_runs": references,
        "reference_h": 2.0 ** -REFERENCE_K,
        "reference_h_max": REFERENCE_H_MAX,
        "adaptive_h0": ADAPTIVE_H0,
        "event_driven_grid": EVENT_DRIVEN_GRID,
        "event_driven": any(has_event_driven(t) for t in helps.values()),
        "adaptive_p_flag": detect_p_flag(helps["bouncing_ball"]),
        "scenes": [{"key": k, "title": t, "program": p, "args": e, "T": T, "reference": r}
                   for k, t, p, e, T, r in SCENES],
        "wall_time": "the examples' wall_s (integration only, not the error measurement): "
                     f"median of {repeats} repeats for runs under {SLOW_RUN_S:g} s of process "
                     "time, 1 repeat above",
    }
    json_path = os.path.join(a.out, "precision_work.json")
    with open(json_path, "w") as fh:
        json.dump(clean({"meta": meta, "runs": results}), fh, indent=1, ensure_ascii=False)
        fh.write("\n")
    failed = sum(1 for r in results if r["status"] != "success")
    print(f"precision_work.py: {len(results)} runs ({failed} not successful) in {elapsed:.1f} s;"
          f" wrote {csv_path} and {json_path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
