#!/usr/bin/env python3
"""Writes workload.md and workload.csv from the run folders of bench/workload.sh.

usage: report.py WORK REPS RESULTS_DIR COMMAND

Per side and repetition WORK/<side>/r<k>/ holds study/ (quicksand study), study.time and
hold.time (/usr/bin/time: wall user system peak-KiB), hold.txt (qs_hold), the candidate's
hold_cross.txt (the candidate holding the baseline's sample) and, with --quick, quick.time.
Times are medians over the repetitions; the physics is that of the first repetition (every
repetition computes the same bits).
"""
import csv
import glob
import json
import math
import os
import statistics
import sys

work, reps, results, command = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4]
sides = ["base", "cand"]


def read_time(path):
    if not os.path.exists(path):
        return None
    wall, user, system, rss = open(path).read().split()[-4:]
    return {"wall": float(wall), "user": float(user) + float(system), "rss_kib": int(rss)}


def read_hold(path):
    rows = {}
    if not os.path.exists(path):
        return rows
    for line in open(path):
        f = line.split()
        if len(f) == 10 and f[0] not in ("factor",):
            rows[f[0]] = {"stable": f[1] == "yes", "broken": int(f[2]), "max_disp": float(f[3]),
                          "time": float(f[4]), "steps": float(f[5]), "sweeps": float(f[6]),
                          "capped": int(f[7]), "wall": float(f[8]), "cpu": float(f[9])}
    return rows


def load(side, rep):
    d = os.path.join(work, side, f"r{rep}")
    study = os.path.join(d, "study")
    seed = json.load(open(os.path.join(study, "samples", "seed_1", "summary.json")))
    dens = json.load(open(os.path.join(study, "samples", "seed_1_max", "summary.json")))
    runs = {}
    for f in sorted(glob.glob(os.path.join(study, "runs", "max", "seed_1_x0", "F*", "summary.json"))):
        r = json.load(open(f))
        runs[r["force_over_cohesion"]] = r
    return {"seed": seed, "density": dens, "runs": runs,
            "study_time": read_time(os.path.join(d, "study.time")),
            "hold_time": read_time(os.path.join(d, "hold.time")),
            "quick_time": read_time(os.path.join(d, "quick.time")),
            "hold": read_hold(os.path.join(d, "hold.txt")),
            "hold_cross": read_hold(os.path.join(d, "hold_cross.txt")),
            "load": open(os.path.join(d, "load_before")).read().split("load average:")[-1].strip()}


data = {s: [load(s, k) for k in range(1, reps + 1)] for s in sides}
commit = {s: open(os.path.join(work, s, "commit")).read().strip() for s in sides}


def med(values):
    values = [v for v in values if v is not None]
    return statistics.median(values) if values else float("nan")


def spread(values):
    values = [v for v in values if v is not None]
    return (min(values), max(values)) if values else (float("nan"), float("nan"))


def fmt(x, digits=1):
    return "–" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{digits}f}"


# Parts of the workload: (label, function of one repetition's data -> (wall s, steps, sweeps/step)).
forces = sorted(data["base"][0]["runs"])


def run_part(force):
    def get(d):
        r = d["runs"].get(force)
        return (r["seconds"], r["steps"], r["mean_sweeps"]) if r else (None, None, None)
    return get


def hold_part(factor):
    def get(d):
        h = d["hold"].get(factor)
        return (h["wall"], h["steps"], h["sweeps"]) if h else (None, None, None)
    return get


parts = [("prepare (settle, F_c search)", lambda d: (d["seed"]["seconds_total"], None, None))]
parts += [(f"penetration F_d/F_c = {f:g}", run_part(f)) for f in forces]
parts += [("hold at 1.0 F_c, 25 units", hold_part("1")), ("hold at 0.9 F_c, 25 units", hold_part("0.9"))]
parts += [("whole study process (wall)", lambda d: (d["study_time"]["wall"], None, None)),
          ("whole workload (study + holds), wall",
           lambda d: (d["study_time"]["wall"] + d["hold_time"]["wall"], None, None)),
          ("whole workload, processor time",
           lambda d: (d["study_time"]["user"] + d["hold_time"]["user"], None, None))]
if data["base"][0]["quick_time"]:
    parts += [("quick preset, all cores (wall)", lambda d: (d["quick_time"]["wall"], None, None)),
              ("quick preset, processor time", lambda d: (d["quick_time"]["user"], None, None))]

lines = [f"# The workload: baseline {commit['base']} against {commit['cand']}", "",
         f"Command: `{command}` (machine `{os.path.basename(results)}`, {reps} repetition(s), "
         "times are medians with min–max; load averages before each study: "
         + "; ".join(f"{s} {d['load']}" for s in sides for d in data[s]) + ").", "",
         "## Cost", "",
         "| part | baseline s | candidate s | ratio | baseline steps | candidate steps "
         "| baseline sweeps/step | candidate sweeps/step |",
         "|---|---|---|---|---|---|---|---|"]
csv_rows = []
for label, get in parts:
    vals = {s: [get(d) for d in data[s]] for s in sides}
    wall = {s: med([v[0] for v in vals[s]]) for s in sides}
    lo_hi = {s: spread([v[0] for v in vals[s]]) for s in sides}
    steps = {s: vals[s][0][1] for s in sides}
    sweeps = {s: vals[s][0][2] for s in sides}
    ratio = wall["base"] / wall["cand"] if wall["cand"] > 0 else float("nan")
    cell = {s: fmt(wall[s]) + (f" ({fmt(lo_hi[s][0])}–{fmt(lo_hi[s][1])})" if reps > 1 else "")
            for s in sides}
    lines.append(f"| {label} | {cell['base']} | {cell['cand']} | **{ratio:.2f}×** | "
                 f"{fmt(steps['base'], 0)} | {fmt(steps['cand'], 0)} | {fmt(sweeps['base'])} | "
                 f"{fmt(sweeps['cand'])} |")
    for s in sides:
        for k, v in enumerate(vals[s]):
            csv_rows.append([commit[s], s, k + 1, label, v[0], v[1], v[2]])

lines += ["", "Ratio: baseline time over candidate time (> 1: the candidate is faster).", "",
          "## Physics", "",
          "| run | baseline | candidate | same? |", "|---|---|---|---|"]


def sample_cell(d):
    s = d["seed"]
    return (f"Bo {s['bond_number']:.1f}, ν {s['volume_fraction']:.4f}, "
            f"check at F_c: {'stable' if d['density'].get('stable_after_removal') else 'NOT stable'}")


b0, c0 = data["base"][0], data["cand"][0]
lines.append(f"| sample | {sample_cell(b0)} | {sample_cell(c0)} | "
             f"Bo within the 1 % bracket: {abs(b0['seed']['bond_number'] / c0['seed']['bond_number'] - 1) <= 0.0101} |")


def run_cell(r):
    v = r["average_velocity"]
    e = r["average_velocity_error"]
    vel = f"{v:.3f} ± {e:.3f}" if v is not None else "no plateau"
    return (f"w/w_T {r['depth_weight_fraction']:.4f}, v_avg {vel}, broken {r['bonds_broken']}, "
            f"{r['stop']}")


for f in forces:
    rb, rc = b0["runs"][f], c0["runs"][f]
    same_w = abs(rb["depth_weight_fraction"] - rc["depth_weight_fraction"]) <= 0.02
    if rb["average_velocity"] is None or rc["average_velocity"] is None:
        same_v = rb["average_velocity"] is None and rc["average_velocity"] is None
    else:
        err = math.hypot(rb["average_velocity_error"], rc["average_velocity_error"])
        same_v = abs(rb["average_velocity"] - rc["average_velocity"]) <= 2.0 * err
    verdict = f"w/w_T: {'yes' if same_w else 'NO'}, v_avg: {'yes' if same_v else 'NO'}"
    lines.append(f"| F_d/F_c = {f:g} | {run_cell(rb)} | {run_cell(rc)} | {verdict} |")


def hold_cell(h, factor):
    x = h.get(factor)
    if not x:
        return "–"
    state = "held" if x["stable"] else f"collapsed at t = {x['time']:.0f}"
    return f"{state} (max displacement {x['max_disp']:.3g}, broken {x['broken']})"


for factor, want in (("1", True), ("0.9", False)):
    hb, hc = b0["hold"], c0["hold"]
    ok = all(h.get(factor, {}).get("stable") == want for h in (hb, hc))
    lines.append(f"| hold at {factor} F_c, own sample | {hold_cell(hb, factor)} | "
                 f"{hold_cell(hc, factor)} | {'yes' if ok else 'NO'} ({'holds' if want else 'collapses'} expected) |")
    hx = c0["hold_cross"]
    if hx:
        okx = hx.get(factor, {}).get("stable") == want
        lines.append(f"| hold at {factor} F_c, the baseline's sample | {hold_cell(hb, factor)} | "
                     f"{hold_cell(hx, factor)} | {'yes' if okx else 'NO'} |")

lines += ["", "Same physics (the criterion of bench/README.md): w/w_T within 0.02; v_avg within two combined stated "
          "errors, 2·√(σ_b² + σ_c²); the sample holding at its F_c and collapsing at 0.9 F_c. The "
          "F_c of each side is that side's own barely-stable search (1 % bracket).", ""]
os.makedirs(results, exist_ok=True)
with open(os.path.join(results, "workload.md"), "w") as f:
    f.write("\n".join(lines))
with open(os.path.join(results, "workload.csv"), "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["commit", "side", "rep", "part", "wall_s", "steps", "sweeps_per_step"])
    w.writerows(csv_rows)
print("\n".join(lines))
