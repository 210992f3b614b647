#!/usr/bin/python3
"""End-to-end check of the study report (ctest study_report_end_to_end; docs/analysis.md §7).

Writes a synthetic runs.csv, samples.csv, parameters.json and two snapshot PNGs with known
parameters (theta = 1/2 and a threshold per density, noise on every run), runs qs_analyze and
scripts/plot_study.py on them, and checks that the report exists and that summary.json recovers
the parameters within the errors it states. Fails (non-zero exit) when matplotlib is missing.

usage: end_to_end.py --analyze QS_ANALYZE --plot PLOT_STUDY.py --work DIR
"""

import argparse
import json
import math
import os
import random
import shutil
import subprocess
import sys

# Known parameters: per density (label, target nu, F_thr / F_c); theta and C shared.
DENSITIES = [("nu0.43", 0.432, 0.42), ("nu0.40", 0.40, 0.33), ("nu0.35", 0.35, 0.22)]
THETA = 0.5
PREFACTOR = 1.3  # v = C (F - F_thr)^theta, length / time
SEEDS = range(1, 7)
FORCES = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 1.0, 1.2, 1.5, 1.8, 2.2, 2.6, 3.0]
VELOCITY_NOISE = 0.04  # relative, per run
DEPTH_NOISE = 0.01  # absolute w / w_T, per run
# Runs this close above the threshold have no constant-velocity window (as in the paper).
PLATEAU_MARGIN = 0.06


def depth(force, nu):
    """w / w_T: a function of F / nu (the paper's collapse at small forces)."""
    x = force / nu
    return 0.0 if x <= 0.6 else 1.0 - math.exp(-(x - 0.6) / 4.0)


def write_inputs(work, rng):
    header = ("density_label,target_volume_fraction,volume_fraction,sample_seed,intruder_x,"
              "force_over_cohesion,depth_weight_fraction,average_velocity,has_plateau,"
              "reached_floor,bonds_broken,run_dir")
    lines = [header]
    for label, target, threshold in DENSITIES:
        for seed in SEEDS:
            nu = target + rng.gauss(0.0, 0.002)
            for force in FORCES:
                w = min(1.0, max(0.0, depth(force, nu) + rng.gauss(0.0, DEPTH_NOISE)))
                plateau = force > threshold + PLATEAU_MARGIN
                v = ""
                if plateau:
                    speed = PREFACTOR * (force - threshold) ** THETA * math.exp(rng.gauss(0.0, VELOCITY_NOISE))
                    v = repr(-speed)  # sinking: y decreases
                lines.append(",".join([
                    label, repr(target), repr(nu), str(seed), "20.0", repr(force), repr(w), v,
                    "true" if plateau else "false", "true" if w > 0.95 else "false",
                    str(int(200 * force)), "runs/%s/s%d/f%g" % (label, seed, force),
                ]))
    with open(os.path.join(work, "runs.csv"), "w") as f:
        f.write("\n".join(lines) + "\n")
    samples = ["sample_seed,volume_fraction_max,volume_fraction_min,bond_number"]
    for seed in SEEDS:
        samples.append("%d,%r,%r,%r" % (seed, 0.428 + 0.023 * rng.random(), 0.327 + 0.023 * rng.random(), 300 + 100 * rng.random()))
    with open(os.path.join(work, "samples.csv"), "w") as f:
        f.write("\n".join(samples) + "\n")
    with open(os.path.join(work, "parameters.json"), "w") as f:
        json.dump({"synthetic": True, "theta": THETA, "grains": {"count": 2000, "mu": 0.3}}, f)


def write_snapshots(report):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    os.makedirs(report, exist_ok=True)
    for name in ("fig1a.png", "fig1b.png", "penetration_example.png"):
        plt.imsave(os.path.join(report, name), np.linspace(0, 1, 64 * 64).reshape(64, 64))


def check(condition, message, failures):
    print(("ok    " if condition else "FAIL  ") + message)
    if not condition:
        failures.append(message)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--analyze", required=True)
    parser.add_argument("--plot", required=True)
    parser.add_argument("--work", required=True)
    args = parser.parse_args()

    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    report = os.path.join(args.work, "report")
    write_inputs(args.work, random.Random(20111))  # Python's Mersenne Twister: stable across versions
    write_snapshots(report)

    subprocess.run([args.analyze, os.path.join(args.work, "runs.csv"), "--out", report], check=True)
    subprocess.run([sys.executable, args.plot, report], check=True)

    failures = []
    for name in ("summary.json", "index.html", "parameters.json", "fig2_depth.csv", "fig2_collapse.csv",
                 "fig3_force_velocity.csv", "fig4_powerlaw.csv"):
        check(os.path.exists(os.path.join(report, name)), "report has " + name, failures)
    for fig in ("fig1", "fig2", "fig2_collapse", "fig3", "fig4"):
        for ext in (".png", ".svg"):
            path = os.path.join(report, fig + ext)
            check(os.path.exists(path) and os.path.getsize(path) > 1000, "report has " + fig + ext, failures)
    with open(os.path.join(report, "index.html")) as f:
        page = f.read()
    check(page.count("data:image/png;base64,") >= 6, "index.html embeds the figures and snapshots", failures)
    check("grains.count" in page, "index.html lists parameters.json", failures)
    check("0.428 – 0.451" in page, "index.html has the paper's numbers", failures)
    # comparison.md: the same side-by-side table as text, one row per quantity of index.html.
    with open(os.path.join(report, "comparison.md")) as f:
        text = f.read()
    check("| ν_max over seeds (after settling) | 0.428 – 0.451 |" in text, "comparison.md has the paper's numbers", failures)
    tables = page[page.index("<h2>The paper's numbers"):page.index("<h2>Figures</h2>")]
    check(text.count("\n| ") == tables.count("<tr>"), "comparison.md has every row of index.html's two tables", failures)

    with open(os.path.join(report, "summary.json")) as f:
        summary = json.load(f)
    check(summary["reference_density_label"] == "nu0.43", "Fig. 3 density is nu0.43", failures)
    check(summary["samples"]["samples"] == len(SEEDS), "samples.csv read", failures)
    for label, target, threshold in DENSITIES:
        d = [x for x in summary["densities"] if x["density_label"] == label][0]
        theta, theta_error = d["exponent"], d["exponent_error"]
        f, f_error = d["threshold_force_over_cohesion"], d["threshold_error"]
        check(abs(theta - THETA) <= 3 * theta_error,
              "%s: theta %.4f +- %.4f recovers %.2f" % (label, theta, theta_error, THETA), failures)
        check(abs(f - threshold) <= 3 * f_error,
              "%s: F_thr %.4f +- %.4f recovers %.2f" % (label, f, f_error, threshold), failures)
        # Plain-number checks too, so that a huge stated error cannot pass them.
        check(theta_error < 0.05 and f_error < 0.05, "%s: errors are small" % label, failures)
        fixed = d["parabola_fixed"]
        check(abs(fixed["threshold_force_over_cohesion"] - threshold) <= 3 * fixed["threshold_error"] + 1e-3,
              "%s: parabola (v = 0 vertex) F_thr %.4f +- %.4f" % (label, fixed["threshold_force_over_cohesion"], fixed["threshold_error"]), failures)
        free = d["parabola_free"]
        check(abs(free["vertex_velocity"]) <= 3 * free["vertex_velocity_error"] + 1e-3,
              "%s: parabola vertex %.4f +- %.4f at v = 0" % (label, free["vertex_velocity"], free["vertex_velocity_error"]), failures)
    nu = summary["collapse"]["nu"]
    nu2 = summary["collapse"]["nu2"]
    check(nu["all"]["quality"] < nu2["all"]["quality"], "depth collapses better with nu (as generated)", failures)
    if failures:
        print("end_to_end: %d check(s) failed" % len(failures))
        return 1
    print("end_to_end: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
