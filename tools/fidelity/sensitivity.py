#!/usr/bin/python3
"""The sensitivity study of docs/fidelity.md: one factor at a time around a base study.

usage: /usr/bin/python3 tools/fidelity/sensitivity.py QUICKSAND OUT [--base STUDY.toml] [--jobs N]
           [--rows NAME,NAME,...] [--list] [--table-only]

Runs `QUICKSAND study BASE --set ... --out OUT/<row>` for every row of ROWS (below), each a set of
--set overrides of the base study (default examples/study_fidelity.toml), then writes
OUT/sensitivity.md and OUT/sensitivity.csv with one line per row:

  - the barely-stable Bond number, nu_max and nu_min (means with the probable error over seeds, and
    ranges), from the row's samples.csv;
  - F_thr/F_c and theta at the densest sample, and the exponent of v against F_d without a
    threshold, from the row's report/summary.json (docs/analysis.md);
  - the shares of the work that went into each sink of the energy budget (docs/experiments.md eq.
    E11) at F_d = F_thr + 0.5 F_c, interpolated linearly in F_d between the row's forces, from its
    runs' summary.json.

and OUT/per_force.md with one line per row and force: w/w_T, the plateau velocity (of the runs
that have one) and the bonds broken, means with the probable error over the row's runs.

A row whose overrides are all penetration keys reuses the base row's samples (copied, with their
completion markers, so the study only runs the penetrations). Studies resume: run the script again
after an interruption. --table-only writes the tables from what is there, running nothing.
Starts every child from an argument vector, never through a shell.
"""

import csv
import json
import math
import os
import shutil
import subprocess
import sys

# The mu_r = 1 calibration of docs/fidelity.md §4 item 8 (with the densities' settling Bo), and the
# denser force list its twelve-force rows use.
MU_R_1 = ["material.rolling_friction=1.0", "settling.bond_number=200"]
DENSE_FORCES = "study.forces=[0.2, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.2, 1.6, 2.0, 2.5]"

# (name, what it varies, overrides). The base row holds the defaults; every other row changes one
# factor (R_I = 8 <r> also widens the box, which must hold 4 intruder diameters).
ROWS = [
    ("base", "defaults", []),
    ("mu_r_0.1", "μ_r = 0.1", ["material.rolling_friction=0.1"]),
    ("mu_r_1", "μ_r = 1", ["material.rolling_friction=1.0"]),
    ("mu_r_3", "μ_r = 3", ["material.rolling_friction=3.0"]),
    ("l_r_mean", "l_r = ⟨r⟩ (0.5)", ["material.rolling_length=0.5"]),
    ("l_r_0.1", "l_r = 0.1 (a length of its own)", ["material.rolling_length=0.1"]),
    ("mu_0.5", "μ = 0.5", ["material.friction=0.5"]),
    ("d_c_0.02", "d_c = 0.02", ["material.cohesion_range=0.02"]),
    ("R_I_3", "R_I = 3⟨r⟩", ["penetration.intruder_radius_factor=3.0"]),
    ("R_I_8", "R_I = 8⟨r⟩ (800 grains, width 32)",
     ["penetration.intruder_radius_factor=8.0", "deposition.grains=800", "deposition.width=32.0"]),
    ("N_1500", "1500 grains, width 40", ["deposition.grains=1500", "deposition.width=40.0"]),
    # One seed and four forces: a 4000-grain run takes up to 37 min, three times a 1500-grain run on
    # average (docs/fidelity.md §3).
    ("N_4000", "4000 grains, width 40 (1 seed, 4 forces)",
     ["deposition.grains=4000", "deposition.width=40.0", "study.seeds=1", "study.forces=[0.4, 0.8, 1.6, 2.5]"]),
    # Not one factor: the paper preset's sample (1500 grains, width 40) at its settling Bo of 1000,
    # which brings nu_max back to the paper's range (docs/fidelity.md §5).
    ("N_1500_Bo_1000", "1500 grains, width 40, settling Bo = 1000 (the paper preset's sample)",
     ["deposition.grains=1500", "deposition.width=40.0", "settling.bond_number=1000"]),
    # Not the paper's stated procedure but closer to [PRE11]'s simulated deposition: the grains
    # land in ten layers, each settling before the next lands (docs/preparation.md section 1).
    ("layers_10", "deposit in 10 layers, each settled", ["deposition.layers=10"]),
    ("Bo_400", "settling Bo = 400", ["settling.bond_number=400"]),
    ("Bo_500", "settling Bo = 500", ["settling.bond_number=500"]),
    ("Bo_1000", "settling Bo = 1000", ["settling.bond_number=1000"]),
    ("step_0.05", "step fraction 0.05", ["penetration.step_fraction=0.05"]),
    ("tol_1e-6", "penetration tolerance 1e-6", ["penetration.tolerance=1e-6"]),
    # Between: at 1e-6 the steps after the intruder meets the compacted debris run to the sweep cap
    # (docs/fidelity.md §3), which a row of 18 runs cannot afford on 2 cores.
    ("tol_1e-5", "penetration tolerance 1e-5", ["penetration.tolerance=1e-5"]),
    # Not one factor: another calibration of the model family (docs/fidelity.md §4). The paper's
    # run names give an intruder weight of 0.07 F_c (docs/model.md §4); with mu_r = 1 the
    # densities need settling Bo 200, whose barely-stable Bo (about 110) puts that weight on an
    # intruder of about 3 <r>.
    ("mu_r_1_Bo_200_R_I_3", "μ_r = 1, settling Bo = 200, R_I = 3⟨r⟩ (W_I ≈ 0.07 F_c)",
     MU_R_1 + ["penetration.intruder_radius_factor=3.0"]),
    # Between it and the defaults: mu_r = 0.5 needs settling Bo 400 for the densities
    # (docs/decisions/0010), and an intruder of 4 <r> for that weight.
    ("mu_r_0.5_Bo_400_R_I_4", "μ_r = 0.5, settling Bo = 400, R_I = 4⟨r⟩ (W_I ≈ 0.07 F_c)",
     ["material.rolling_friction=0.5", "settling.bond_number=400",
      "penetration.intruder_radius_factor=4.0"]),
    # The mu_r = 1 calibration again, on twelve forces (denser between 0.5 and 1 F_c, where its
    # depth threshold lies), and with an intruder of 2 <r> at 2.25 times the grains' density: the
    # same weight on half the bonds' front.
    ("mu_r_1_Bo_200_R_I_3_dense", "μ_r = 1, settling Bo = 200, R_I = 3⟨r⟩, twelve forces",
     MU_R_1 + ["penetration.intruder_radius_factor=3.0", DENSE_FORCES]),
    ("mu_r_1_Bo_200_R_I_2_dense",
     "μ_r = 1, settling Bo = 200, R_I = 2⟨r⟩ of 2.25 ρ (the same W_I), twelve forces",
     MU_R_1 + ["penetration.intruder_radius_factor=2.0", "penetration.intruder_density_factor=2.25",
               DENSE_FORCES]),
]
ENERGY = ("kinetic", "bond_breaking", "cohesion_other", "rolling", "sliding", "impact", "drag")


def penetration_only(overrides):
    return bool(overrides) and all(o.startswith("penetration.") for o in overrides)


def run_row(quicksand, base, out, name, overrides, jobs):
    folder = os.path.join(out, name)
    if penetration_only(overrides):
        source = os.path.join(out, "base", "samples")
        target = os.path.join(folder, "samples")
        if not os.path.isdir(source):
            sys.exit("sensitivity.py: row %s reuses the base row's samples: run the base row first" % name)
        if not os.path.isdir(target):
            shutil.copytree(source, target)
    args = [quicksand, "study", base, "--out", folder, "--jobs", str(jobs), "-q"]
    for o in overrides:
        args += ["--set", o]
    print("sensitivity.py: row %s: %s" % (name, " ".join(args[1:])), flush=True)
    result = subprocess.run(args)
    if result.returncode != 0:
        print("sensitivity.py: row %s: quicksand exited with %d" % (name, result.returncode), flush=True)


def mean_error(values):
    """Mean and probable error sigma / sqrt(n - 1) (docs/analysis.md eq. A2)."""
    n = len(values)
    if n == 0:
        return float("nan"), float("nan")
    m = sum(values) / n
    if n < 2:
        return m, float("nan")
    var = sum((v - m) ** 2 for v in values) / n
    return m, math.sqrt(var) / math.sqrt(n - 1)


def runs_by_force(folder):
    """The rows of folder/runs.csv grouped by F_d/F_c ({} when there is no table)."""
    runs_csv = os.path.join(folder, "runs.csv")
    by_force = {}
    if os.path.exists(runs_csv):
        for row in csv.DictReader(open(runs_csv, newline="")):
            by_force.setdefault(float(row["force_over_cohesion"]), []).append(row)
    return by_force


def shares_at(folder, force):
    """Energy shares at `force`, interpolated between the forces the runs have (mean over seeds)."""
    by_force = {}
    for f, runs in runs_by_force(folder).items():
        for row in runs:
            path = os.path.join(folder, row["run_dir"], "summary.json")
            try:
                s = json.load(open(path))
            except OSError:
                continue
            if "energy" in s:
                by_force.setdefault(f, []).append(s["energy"]["shares"])
    if not by_force or math.isnan(force):
        return None
    forces = sorted(by_force)
    mean = {f: {k: sum(x[k] for x in by_force[f]) / len(by_force[f]) for k in ENERGY} for f in forces}
    if force <= forces[0]:
        return mean[forces[0]]
    if force >= forces[-1]:
        return mean[forces[-1]]
    for a, b in zip(forces, forces[1:]):
        if a <= force <= b:
            w = (force - a) / (b - a)
            return {k: (1 - w) * mean[a][k] + w * mean[b][k] for k in ENERGY}
    return None


def summarize(out, name):
    folder = os.path.join(out, name)
    row = {"row": name}
    samples = os.path.join(folder, "samples.csv")
    if os.path.exists(samples):
        rows = list(csv.DictReader(open(samples, newline="")))
        for key, column in (("bo", "bond_number"), ("nu_max", "volume_fraction_max"), ("nu_min", "volume_fraction_min")):
            values = [float(r[column]) for r in rows]
            row[key], row[key + "_error"] = mean_error(values)
            row[key + "_range"] = (min(values), max(values)) if values else (float("nan"),) * 2
        row["seeds"] = len(rows)
    summary = os.path.join(folder, "report", "summary.json")
    f_thr = float("nan")
    if os.path.exists(summary):
        s = json.load(open(summary))
        densest = max(s["densities"], key=lambda d: d["volume_fraction"]["mean"]) if s["densities"] else None
        if densest:
            row["runs"] = densest["runs"]
            row["plateau_forces"] = densest["plateau_forces"]
            p = densest.get("power_law")
            if p:
                f_thr = p["threshold_force_over_cohesion"]
                row["f_thr"], row["f_thr_error"] = f_thr, p["threshold_error"]
                row["theta"], row["theta_error"] = p["exponent"], p["exponent_error"]
                row["edge"] = p["threshold_at_scan_edge"]
            z = densest.get("power_law_without_threshold")
            if z:
                row["theta0"], row["theta0_error"] = z["exponent"], z["exponent_error"]
            row["depth_threshold"] = densest.get("depth_threshold_force_over_cohesion")
    shares = shares_at(folder, f_thr + 0.5 if not math.isnan(f_thr) else float("nan"))
    if shares:
        row.update({"share_" + k: v for k, v in shares.items()})
    return row


def per_force(out, name):
    """Lines of the per-force table of one row: w/w_T, the plateau velocity and the bonds broken,
    means with the probable error over the row's runs at each force (all densities together)."""
    by_force = runs_by_force(os.path.join(out, name))
    lines = []
    for force in sorted(by_force):
        runs = by_force[force]
        plateau = [float(r["average_velocity"]) for r in runs
                   if r["has_plateau"] in ("1", "true") and r["average_velocity"] not in ("", "null")]
        depth = mean_error([float(r["depth_weight_fraction"]) for r in runs])
        velocity = mean_error(plateau)
        broken = mean_error([float(r["bonds_broken"]) for r in runs])
        lines.append("| %s | %g | %s | %s | %d/%d | %s |" % (
            name, force, fmt(*depth), fmt(*velocity, d=2) if plateau else "–", len(plateau), len(runs),
            fmt(*broken, d=1)))
    return lines


def fmt(x, e=None, d=3):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "–"
    if e is None or (isinstance(e, float) and math.isnan(e)):
        return "%.*f" % (d, x)
    return "%.*f ± %.*f" % (d, x, d, e)


def write_tables(out, rows):
    head = ["row", "varies", "seeds", "barely-stable Bo", "ν_max", "ν_min", "F_thr/F_c", "θ", "θ without F_thr",
            "plateau forces", "energy at F_thr + 0.5 F_c: rolling / sliding / impact / bonds / other cohesive / kinetic"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    described = {n: d for n, d, _ in ROWS}
    for r in rows:
        energy = "–"
        if "share_rolling" in r:
            energy = " / ".join("%.0f %%" % (100 * r["share_" + k]) for k in ("rolling", "sliding", "impact", "bond_breaking", "cohesion_other", "kinetic"))
        lines.append("| " + " | ".join([
            r["row"], described.get(r["row"], ""), str(r.get("seeds", "–")),
            fmt(r.get("bo"), r.get("bo_error"), 0),
            fmt(r.get("nu_max"), r.get("nu_max_error")) + (" (%.3f–%.3f)" % r["nu_max_range"] if "nu_max_range" in r else ""),
            fmt(r.get("nu_min"), r.get("nu_min_error")) + (" (%.3f–%.3f)" % r["nu_min_range"] if "nu_min_range" in r else ""),
            fmt(r.get("f_thr"), r.get("f_thr_error")) + (" (scan edge)" if r.get("edge") else ""),
            fmt(r.get("theta"), r.get("theta_error"), 2),
            fmt(r.get("theta0"), r.get("theta0_error"), 2),
            str(r.get("plateau_forces", "–")),
            energy,
        ]) + " |")
    with open(os.path.join(out, "sensitivity.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    forces = ["| row | F_d/F_c | w/w_T | v_avg (runs with a plateau) | plateaus | bonds broken |",
              "|---|---|---|---|---|---|"]
    for r in rows:
        forces += per_force(out, r["row"])
    with open(os.path.join(out, "per_force.md"), "w") as f:
        f.write("\n".join(forces) + "\n")
    keys = sorted({k for r in rows for k in r})
    with open(os.path.join(out, "sensitivity.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: (json.dumps(v) if isinstance(v, tuple) else v) for k, v in r.items()})
    print("\n".join(lines))


def main(argv):
    args = [a for a in argv[1:]]
    if "--list" in args:
        for name, what, overrides in ROWS:
            print("%-10s %-40s %s" % (name, what, " ".join(overrides)))
        return 0
    if len(args) < 2 or args[0] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if args and args[0] in ("-h", "--help") else 2
    quicksand, out = os.path.abspath(args[0]), os.path.abspath(args[1])
    here = os.path.dirname(os.path.abspath(__file__))
    base = os.path.join(here, "..", "..", "examples", "study_fidelity.toml")
    jobs, names, table_only = os.cpu_count() or 1, None, False
    rest = args[2:]
    while rest:
        a = rest.pop(0)
        if a == "--base":
            base = rest.pop(0)
        elif a == "--jobs":
            jobs = int(rest.pop(0))
        elif a == "--rows":
            names = rest.pop(0).split(",")
        elif a == "--table-only":
            table_only = True
        else:
            sys.exit("sensitivity.py: unknown option %s" % a)
    known = {n for n, _, _ in ROWS}
    for n in names or []:
        if n not in known:
            sys.exit("sensitivity.py: unknown row %s (see --list)" % n)
    os.makedirs(out, exist_ok=True)
    selected = [r for r in ROWS if names is None or r[0] in names]
    if not table_only:
        for name, _, overrides in selected:
            run_row(quicksand, os.path.abspath(base), out, name, overrides, jobs)
    rows = [summarize(out, n) for n, _, _ in ROWS if os.path.isdir(os.path.join(out, n))]
    write_tables(out, rows)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
