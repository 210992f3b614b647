#!/usr/bin/python3
"""Figures and report of a quicksand study (docs/analysis.md section 6).

usage: /usr/bin/python3 scripts/plot_study.py REPORT_DIR

Reads REPORT_DIR/summary.json and the fig*.csv that `qs_analyze RUNS.csv --out REPORT_DIR` wrote,
draws Fig. 1-4 of Kadau, Andrade & Herrmann, Granular Matter 2011 [QS11] as PNG and SVG, and
writes REPORT_DIR/index.html: self-contained (PNG embedded as base64), the paper's numbers beside
quicksand's, the parameters (REPORT_DIR/parameters.json if present) and links to the raw tables,
and REPORT_DIR/comparison.md: the same side-by-side table, fits per density and notes as text.

Fig. 1 (sample snapshots) is taken from REPORT_DIR/fig1a.png and fig1b.png when another step
drew them; without them it is skipped with a note. Any REPORT_DIR/penetration*.png (snapshots of
runs, drawn elsewhere) are embedded in a section of their own. Runs with Debian's python3-matplotlib and
python3-numpy (docs/decisions/0007-plotting-with-matplotlib.md); `python3` first on PATH may be a
different interpreter without them.
"""

import base64
import csv
import datetime
import html
import json
import math
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError as error:  # loud, so that CI without the packages fails
    sys.exit(
        "plot_study.py: %s. Install Debian's python3-matplotlib and python3-numpy "
        "(scripts/install-deps.sh) and run with /usr/bin/python3." % error
    )

# Reproducible SVG: fixed element ids, no date in the metadata.
matplotlib.rcParams["svg.hashsalt"] = "quicksand"
matplotlib.rcParams["font.size"] = 10

# The paper's numbers (docs/analysis.md table 1; docs/model.md section 7).
PAPER_NU_MAX = (0.428, 0.451)
PAPER_NU_MIN = (0.327, 0.35)
PAPER_THRESHOLD = 0.42  # F_thr / F_c at nu = 0.432
PAPER_EXPONENTS = [(0.43, 0.50, 0.02), (0.40, 0.49, 0.02), (0.35, 0.50, 0.02)]
PAPER_PULLOUT = 3.0  # "up to three times one's weight" with cohesion completely restored
# A density of ours stands for a paper density when their nu differ by at most this.
DENSITY_MATCH = 0.015
# summary.json writes a number it does not have (an error of one run, a non-finite result) as null
# (docs/analysis.md section 5.3). Here such a number becomes NaN, which fmt() prints as "—" and
# every comparison leaves false; a fit or a range that could not be made stays None.
OPTIONAL_OBJECTS = {"power_law", "power_law_without_threshold", "parabola_free", "parabola_fixed", "samples", "samples_csv", "extras", "intact",
                    "collapsed", "average_velocity_without", "average_velocity_with", "pull_force_over_drive",
                    "pull_force_over_weight", "pull_force_over_cohesion"}


def numbers_from_null(value, key=None):
    if isinstance(value, dict):
        return {k: numbers_from_null(v, k) for k, v in value.items()}
    if isinstance(value, list):
        return [numbers_from_null(v, key) for v in value]
    if value is None and key not in OPTIONAL_OBJECTS:
        return float("nan")
    return value


class Report:
    """The report folder: summary.json and the figure tables."""

    def __init__(self, folder):
        self.folder = folder
        path = os.path.join(folder, "summary.json")
        if not os.path.exists(path):
            sys.exit("plot_study.py: %s not found; run qs_analyze RUNS.csv --out %s first" % (path, folder))
        with open(path) as f:
            self.summary = numbers_from_null(json.load(f))
        self.depth = self.table("fig2_depth.csv")
        self.collapse = self.table("fig2_collapse.csv")
        self.velocity = self.table("fig3_force_velocity.csv")
        self.powerlaw = self.table("fig4_powerlaw.csv")
        self.densities = self.summary["densities"]
        # Densest first, as the paper's legends.
        self.densities.sort(key=lambda d: -d["volume_fraction"]["mean"])
        # One colour per density in every figure.
        self.color = dict(zip((d["density_label"] for d in self.densities), colors(len(self.densities))))
        self.figures = []  # (title, png path, svg path, caption)
        self.notes = []
        # The study folder around the report: runs.csv and each run's series and summary, and the
        # other experiments' tables, when the report sits in a study's folder.
        self.study = os.path.dirname(os.path.abspath(folder))
        self.runs = self.study_table("runs.csv")
        self.shear = self.study_table("shear.csv")

    def study_table(self, name):
        path = os.path.join(self.study, name)
        if not os.path.exists(path):
            return []
        with open(path, newline="") as f:
            return list(csv.DictReader(f))

    def run(self, row):
        """(series rows, summary) of one run of runs.csv, or None when its files are missing."""
        folder = os.path.join(self.study, row["run_dir"])
        try:
            with open(os.path.join(folder, "series.csv"), newline="") as f:
                series = list(csv.DictReader(f))
            with open(os.path.join(folder, "summary.json")) as f:
                summary = numbers_from_null(json.load(f))
        except OSError:
            return None
        return series, summary

    def table(self, name):
        path = os.path.join(self.folder, name)
        if not os.path.exists(path):
            sys.exit("plot_study.py: %s not found" % path)
        with open(path, newline="") as f:
            return list(csv.DictReader(f))

    def density(self, label):
        for d in self.densities:
            if d["density_label"] == label:
                return d
        return None

    def save(self, fig, name, title, caption):
        png = os.path.join(self.folder, name + ".png")
        svg = os.path.join(self.folder, name + ".svg")
        fig.savefig(png, dpi=150, metadata={"Software": None})
        fig.savefig(svg, metadata={"Date": None})
        plt.close(fig)
        self.figures.append((title, png, svg, caption))


def number(row, key):
    text = row.get(key, "")
    return float(text) if text not in ("", None) else float("nan")


def rows_of(rows, label, key="density_label"):
    return [r for r in rows if r[key] == label]


def colors(n):
    cmap = plt.get_cmap("viridis")
    return [cmap(0.85 * i / max(1, n - 1)) for i in range(n)]


def nu_label(d):
    return "ν = %.3f" % d["volume_fraction"]["mean"]


# ------------------------------------------------------------------------------------- figures


def figure1(rep):
    paths = [os.path.join(rep.folder, n) for n in ("fig1a.png", "fig1b.png")]
    present = [p for p in paths if os.path.exists(p)]
    if not present:
        rep.notes.append("Fig. 1 skipped: no fig1a.png / fig1b.png (sample snapshots) in the report folder.")
        return
    fig, axes = plt.subplots(1, len(present), figsize=(4.0 * len(present), 4.0), squeeze=False)
    for ax, path, letter in zip(axes[0], present, "ab"):
        ax.imshow(plt.imread(path))
        ax.set_axis_off()
        ax.set_title("%s) %s" % (letter, os.path.basename(path)))
    fig.tight_layout()
    samples = rep.summary.get("samples")
    caption = "Sample after settling, before any removal (a: maximal density) and after removing every loose end (b: minimal density)."
    if samples:
        caption += " Over %d samples ν_max = %.3f–%.3f, ν_min = %.3f–%.3f." % (
            samples["samples"],
            samples["volume_fraction_max"]["min"],
            samples["volume_fraction_max"]["max"],
            samples["volume_fraction_min"]["min"],
            samples["volume_fraction_min"]["max"],
        )
    rep.save(fig, "fig1", "Fig. 1: samples of maximal and minimal density", caption)


def draw_depth(ax, rep, rows, xkey, legend=True):
    for d in rep.densities:
        c = rep.color[d["density_label"]]
        mine = rows_of(rows, d["density_label"])
        x = [number(r, xkey) for r in mine]
        y = [number(r, "depth_weight_fraction") for r in mine]
        e = [number(r, "depth_weight_fraction_error") for r in mine]
        e = [0.0 if math.isnan(v) else v for v in e]
        ax.errorbar(x, y, yerr=e, marker="o", ms=3, lw=1, capsize=2, color=c, label=nu_label(d) if legend else None)


def collapse_text(rep, key):
    c = rep.summary["collapse"][key]
    if "all" not in c:
        return "no collapse measure: %s" % c.get("note", "")
    return "quality: small F %.3g, large F %.3g" % (c["small_forces"]["quality"], c["large_forces"]["quality"])


def figure2(rep):
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    draw_depth(ax, rep, rep.depth, "force_over_cohesion")
    ax.set_xlabel("$F_d / F_c$")
    ax.set_ylabel("$w / w_T$")
    ax.legend(loc="upper left", fontsize=8)
    inset = ax.inset_axes([0.58, 0.1, 0.38, 0.38])
    draw_depth(inset, rep, rows_of(rep.collapse, "nu", "scaling"), "scaled_force", legend=False)
    inset.set_xlabel("$F_d / (F_c\\,\\nu)$", fontsize=8)
    inset.tick_params(labelsize=7)
    fig.tight_layout()
    rep.save(
        fig,
        "fig2",
        "Fig. 2: penetration depth against force",
        "w/w_T (weight of the grains above the intruder over the total) against F_d/F_c per density, "
        "means over samples with the probable error. Inset: force divided by ν (%s)." % collapse_text(rep, "nu"),
    )

    fig, axes = plt.subplots(1, 2, figsize=(10.0, 4.2), sharey=True)
    for ax, key, label in zip(axes, ("nu", "nu2"), ("$F_d / (F_c\\,\\nu)$", "$F_d / (F_c\\,\\nu^2)$")):
        draw_depth(ax, rep, rows_of(rep.collapse, key, "scaling"), "scaled_force")
        ax.set_xlabel(label)
        ax.set_title(collapse_text(rep, key), fontsize=9)
        c = rep.summary["collapse"][key]
        if "all" in c:
            ax.axvline(c["small_forces"]["range"][1], color="grey", lw=0.8, ls=":")
    axes[0].set_ylabel("$w / w_T$")
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    rep.save(
        fig,
        "fig2_collapse",
        "Fig. 2 inset: collapse with ν and ν² scaling",
        "Depth curves with the force divided by ν (left) and ν² (right). The quality is the mean "
        "variance between the interpolated curves over the squared mean curve (0 is a perfect "
        "collapse), on the lower and upper half of the common range (dotted line).",
    )


def parabola_curve(fit, v):
    return fit["threshold_force_over_cohesion"] + fit["a"] * v * v + fit["b"] * v


def figure3(rep):
    label = rep.summary.get("reference_density_label", "")
    d = rep.density(label)
    mine = rows_of(rep.velocity, label)
    if d is None or not mine:
        rep.notes.append("Fig. 3 skipped: no plateau velocities at the reference density '%s'." % label)
        return
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    used = [r for r in mine if r["used_in_fit"] == "true"]
    unused = [r for r in mine if r["used_in_fit"] != "true"]
    for group, style, name in ((used, "o", "fitted"), (unused, "o", "not fitted (few plateau runs)")):
        if not group:
            continue
        v = [number(r, "average_velocity") for r in group]
        f = [number(r, "force_over_cohesion") for r in group]
        e = [0.0 if math.isnan(number(r, "average_velocity_error")) else number(r, "average_velocity_error") for r in group]
        ax.errorbar(
            v, f, xerr=e, fmt=style, ms=4, capsize=2, color="k",
            mfc="k" if group is used else "none", label=name,
        )
    vmax = max(number(r, "average_velocity") for r in mine)
    for key, color, name in (("parabola_free", "C0", "vertex free"), ("parabola_fixed", "C3", "vertex at v = 0")):
        fit = d.get(key)
        if not fit:
            continue
        # From the vertex when it lies a little left of v = 0; a far vertex (a ~ 0) is not drawn to.
        lo = max(min(0.0, fit["vertex_velocity"]), -0.5 * vmax)
        v = np.linspace(lo, 1.05 * vmax, 200)
        ax.plot(
            v, parabola_curve(fit, v), color=color, lw=1.2,
            label="%s: $F_{thr}/F_c$ = %.3f ± %.3f" % (name, fit["threshold_force_over_cohesion"], fit["threshold_error"]),
        )
    ax.set_xlabel("$v_{avg}$ (|plateau velocity|)")
    ax.set_ylabel("$F_d / F_c$")
    ax.set_title("%s (%s)" % (label, nu_label(d)), fontsize=9)
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    rep.save(
        fig,
        "fig3",
        "Fig. 3: force against average velocity",
        "Mean plateau speed against the driving force at the density closest to ν = %.3f, with the "
        "parabolic fits F_d = F_thr + a v² + b v (vertex free) and F_d = F_thr + a v² (vertex at v = 0)."
        % rep.summary["options"]["reference_volume_fraction"],
    )


def figure4(rep):
    fitted = [d for d in rep.densities if d.get("power_law")]
    if not fitted:
        rep.notes.append("Fig. 4 skipped: no density has a power-law fit.")
        return
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    for d in fitted:
        c = rep.color[d["density_label"]]
        p = d["power_law"]
        mine = rows_of(rep.powerlaw, d["density_label"])
        x = np.array([number(r, "force_minus_threshold") for r in mine])
        y = np.array([number(r, "average_velocity") for r in mine])
        e = np.array([number(r, "average_velocity_error") for r in mine])
        e = np.where(np.isnan(e), 0.0, e)
        ax.errorbar(x, y, yerr=e, fmt="o", ms=4, capsize=2, color=c)
        xs = np.geomspace(x.min() * 0.8, x.max() * 1.25, 50)
        ax.plot(
            xs, math.exp(p["log_prefactor"]) * xs ** p["exponent"], color=c, lw=1.2,
            label="%s: θ = %.3f ± %.3f, $F_{thr}/F_c$ = %.3f" % (nu_label(d), p["exponent"], p["exponent_error"], p["threshold_force_over_cohesion"]),
        )
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("$(F_d - F_{thr}) / F_c$")
    ax.set_ylabel("$v_{avg}$")
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    rep.save(
        fig,
        "fig4",
        "Fig. 4: power law of velocity against force above threshold",
        "v_avg against F_d − F_thr on log–log axes, F_thr chosen per density for the smallest "
        "residual of the log–log fit; θ's error is the larger of the change of θ when F_thr moves "
        "by ±5 % and the regression's standard error.",
    )


def runs_by_density_and_force(rep):
    """{density label: {force: [runs.csv rows]}} over the densities of the report."""
    out = {}
    for r in rep.runs:
        out.setdefault(r["density_label"], {}).setdefault(number(r, "force_over_cohesion"), []).append(r)
    return out


def figure_traces(rep):
    """v(t) of every run, one panel per density and force, with each run's plateau window."""
    grid = runs_by_density_and_force(rep)
    labels = [d["density_label"] for d in rep.densities if d["density_label"] in grid]
    if not labels:
        rep.notes.append("Velocity traces skipped: no runs.csv with run folders beside the report.")
        return
    forces = sorted({f for lab in labels for f in grid[lab]})
    per_row = min(len(forces), 6)
    lines = (len(forces) + per_row - 1) // per_row  # rows of panels per density
    fig, axes = plt.subplots(len(labels) * lines, per_row, figsize=(2.1 * per_row + 0.6, 1.7 * len(labels) * lines + 0.6),
                             squeeze=False, sharex=False, sharey=False)
    for ax in axes.flat:
        ax.set_axis_off()
    for i, lab in enumerate(labels):
        d = rep.density(lab)
        for j, f in enumerate(forces):
            ax = axes[i * lines + j // per_row][j % per_row]
            ax.set_axis_on()
            ax.tick_params(labelsize=5)
            rows = grid[lab].get(f, [])
            if not rows:
                ax.set_axis_off()
                continue
            top = 0.0
            for k, row in enumerate(rows):
                run = rep.run(row)
                if run is None:
                    continue
                series, summary = run
                t0 = number(series[0], "time")
                t = [number(s, "time") - t0 for s in series]
                v = [-number(s, "vy") for s in series]
                top = max(top, max(v))
                line, = ax.plot(t, v, lw=0.5, alpha=0.8)
                p = summary.get("plateau") or {}
                if summary.get("has_plateau") and "t_begin" in p:
                    ax.axvspan(p["t_begin"] - t0, p["t_end"] - t0, color=line.get_color(), alpha=0.15, lw=0)
                    ax.hlines(summary["average_velocity"], p["t_begin"] - t0, p["t_end"] - t0, color=line.get_color(), lw=1.2)
            ax.set_ylim(bottom=min(0.0, ax.get_ylim()[0]), top=max(1e-9, 1.1 * top))
            ax.set_title("%s, $F_d/F_c$ = %g" % (nu_label(d), f), fontsize=6)
            if j % per_row == 0:
                ax.set_ylabel("$-v_y$", fontsize=6)
            ax.set_xlabel("t", fontsize=6)
    fig.tight_layout(pad=0.3, h_pad=0.3, w_pad=0.2)
    rep.save(
        fig,
        "fig_traces",
        "Velocity traces of every run",
        "The intruder's sinking speed −v_y(t) of every run (one line per sample), per density (rows) and "
        "force (columns). The shaded band and the thick line are the run's plateau window and v_avg "
        "(docs/experiments.md eqs. E2-E4); a run without a plateau has neither. Judge from these whether "
        "each v_avg is a real plateau.",
    )


ENERGY_TERMS = (("kinetic", "kinetic"), ("bond_breaking", "bonds broken (F_c d_c)"), ("cohesion_other", "other cohesive work"),
                ("rolling", "rolling friction"), ("sliding", "sliding friction"), ("impact", "impacts and contacts"),
                ("drag", "drag"))


def figure_energy(rep):
    """Where the work of the drive and of gravity went, per density, against force."""
    grid = runs_by_density_and_force(rep)
    labels = [d["density_label"] for d in rep.densities if d["density_label"] in grid]
    rows_out = []
    panels = []
    for lab in labels:
        forces, shares = [], {k: [] for k, _ in ENERGY_TERMS}
        for f in sorted(grid[lab]):
            values = {k: [] for k, _ in ENERGY_TERMS}
            for row in grid[lab][f]:
                run = rep.run(row)
                if run is None or "energy" not in run[1]:
                    continue
                for k, _ in ENERGY_TERMS:
                    values[k].append(run[1]["energy"]["shares"][k])
            if not values["rolling"]:
                continue
            forces.append(f)
            for k, _ in ENERGY_TERMS:
                shares[k].append(sum(values[k]) / len(values[k]))
        if forces:
            panels.append((lab, forces, shares))
    if not panels:
        rep.notes.append("Energy budget skipped: the runs have no energy budget in their summaries.")
        return
    fig, axes = plt.subplots(1, len(panels), figsize=(3.6 * len(panels) + 1.2, 3.4), squeeze=False, sharey=True)
    for ax, (lab, forces, shares) in zip(axes[0], panels):
        x = np.arange(len(forces))
        bottom = np.zeros(len(forces))
        for k, name in ENERGY_TERMS:
            h = np.array(shares[k])
            ax.bar(x, h, bottom=bottom, label=name, width=0.8)
            bottom += h
        ax.set_xticks(x)
        ax.set_xticklabels(["%g" % f for f in forces], fontsize=6, rotation=90)
        ax.set_xlabel("$F_d / F_c$")
        ax.set_title(nu_label(rep.density(lab)), fontsize=8)
    axes[0][0].set_ylabel("share of the work done")
    axes[0][-1].legend(fontsize=6, loc="center left", bbox_to_anchor=(1.0, 0.5))
    fig.tight_layout()
    rep.save(
        fig,
        "fig_energy",
        "Energy budget: what resists the intruder",
        "Mean share over samples of the work done by the drive and by gravity on the grains that went into "
        "each sink (docs/experiments.md eq. E11): kinetic energy left, the bonds broken (F_c d_c each), the "
        "other cohesive work, rolling and sliding friction, impacts, drag. Each run's budget closes to "
        "round-off (its closure is in its summary.json).",
    )


def figure_shear(rep):
    if not rep.shear:
        return
    fig, ax = plt.subplots(figsize=(5.6, 4.2))
    for state, color in (("intact", "C0"), ("collapsed", "C3")):
        rows = [r for r in rep.shear if r["state"] == state and r["failed"] in ("1", "true")]
        if not rows:
            continue
        s = [number(r, "normal_stress") for r in rows]
        t = [number(r, "shear_strength") for r in rows]
        ax.plot(s, t, "o", color=color, ms=4, label=state)
        line = ((rep.summary.get("extras") or {}).get("shear") or {}).get(state)
        if line:
            xs = np.linspace(0.0, max(s) * 1.05, 20)
            ax.plot(xs, line["intercept"] + line["slope"] * xs, color=color, lw=1,
                    label="τ = %.3g + %.3g σ_v" % (line["intercept"], line["slope"]))
    ax.set_xlabel("σ_v (weight above the plane per length)")
    ax.set_ylabel("τ (shear strength)")
    ax.set_yscale("symlog", linthresh=1.0)
    ax.legend(fontsize=8)
    fig.tight_layout()
    rep.save(
        fig,
        "fig_shear",
        "Shear strength before and after the collapse",
        "Direct shear at several depths (docs/experiments.md §4): the intact bonded network (blue) and the same "
        "sample with every bond cleared and relaxed (red), with the least-squares lines τ = a + b σ_v. Field and "
        "model [QS11]: depth-independent before the collapse, Mohr–Coulomb after.",
    )


# -------------------------------------------------------------------------------- comparisons


def missing(x):
    return x is None or (isinstance(x, float) and math.isnan(x))


def fmt(x, err=None, digits=3):
    if missing(x):
        return "—"
    if missing(err):
        return "%.*f" % (digits, x)
    return "%.*f ± %.*f" % (digits, x, digits, err)


def nearest_density(rep, nu):
    best = None
    for d in rep.densities:
        # The measured ν: a target below a seed's minimal fraction is not reached.
        distance = abs(d["volume_fraction"]["mean"] - nu)
        if distance <= DENSITY_MATCH and (best is None or distance < abs(best["volume_fraction"]["mean"] - nu)):
            best = d
    return best


def verdict(condition):
    if condition is None:
        return "n/a"
    return "yes" if condition else "no"


def comparison_rows(rep):
    """(quantity, paper, quicksand, agrees? with its test) rows of the report's main table."""
    rows = []
    s = rep.summary.get("samples")
    if s:
        vmax, vmin = s["volume_fraction_max"], s["volume_fraction_min"]
        rows.append((
            "ν_max over seeds (after settling)", "%.3f – %.3f" % PAPER_NU_MAX,
            "%.3f – %.3f (mean %s, %d samples)" % (vmax["min"], vmax["max"], fmt(vmax["mean"]["mean"], vmax["mean"]["error"]), s["samples"]),
            verdict(vmax["max"] >= PAPER_NU_MAX[0] and vmax["min"] <= PAPER_NU_MAX[1]) + " (ranges overlap)",
        ))
        rows.append((
            "ν_min over seeds (all loose ends removed)", "%.3f – %.3f" % PAPER_NU_MIN,
            "%.3f – %.3f (mean %s)" % (vmin["min"], vmin["max"], fmt(vmin["mean"]["mean"], vmin["mean"]["error"])),
            verdict(vmin["max"] >= PAPER_NU_MIN[0] and vmin["min"] <= PAPER_NU_MIN[1]) + " (ranges overlap)",
        ))
    else:
        rows.append(("ν_max, ν_min over seeds", "0.428 – 0.451, 0.327 – 0.35", "no samples.csv", "n/a"))

    ref = rep.density(rep.summary.get("reference_density_label", ""))
    if ref:
        where = " (%s)" % nu_label(ref)
        for key, name in (("parabola_fixed", "vertex at v = 0"), ("parabola_free", "vertex free")):
            fit = ref.get(key)
            ours = fmt(fit["threshold_force_over_cohesion"], fit["threshold_error"]) if fit else "no fit"
            agrees = None
            if fit:
                agrees = abs(fit["threshold_force_over_cohesion"] - PAPER_THRESHOLD) <= 2 * fit["threshold_error"]
            rows.append(("F_thr/F_c at ν = 0.432, parabola " + name + where, "≈ 0.42", ours, verdict(agrees) + " (within 2σ)"))
        p = ref.get("power_law")
        rows.append((
            "F_thr/F_c at ν = 0.432, best power law" + where, "≈ 0.42",
            fmt(p["threshold_force_over_cohesion"], p["threshold_error"]) if p else "no fit",
            verdict(abs(p["threshold_force_over_cohesion"] - PAPER_THRESHOLD) <= 2 * p["threshold_error"] if p else None) + " (within 2σ)",
        ))
        dt = ref.get("depth_threshold_force_over_cohesion")
        rows.append((
            "F_thr consistent with the w/w_T threshold" + where, "yes",
            "w/w_T reaches %.2g at F_d/F_c = %s" % (rep.summary["options"]["depth_threshold_level"], fmt(dt)),
            "n/a (compare with the rows above)",
        ))
        free = ref.get("parabola_free")
        if free:
            vmax = max([q for q in (number(r, "average_velocity") for r in rows_of(rep.velocity, ref["density_label"])) if not math.isnan(q)] or [float("nan")])
            rows.append((
                "parabola vertex" + where, "≈ at v = 0",
                "v* = %s (%.1f %% of the largest v_avg)" % (fmt(free["vertex_velocity"], free["vertex_velocity_error"], 4), 100 * free["vertex_velocity"] / vmax),
                verdict(abs(free["vertex_velocity"]) <= 2 * free["vertex_velocity_error"] or abs(free["vertex_velocity"]) < 0.05 * vmax) + " (within 2σ or 5 % of v range)",
            ))
        fixed = ref.get("parabola_fixed")
        if free and fixed:
            rows.append((
                "fixed and free parabola nearly identical" + where, "yes",
                "RMS residual %.3g (fixed) vs %.3g (free)" % (fixed["residual_rms"], free["residual_rms"]),
                verdict(fixed["residual_rms"] <= 1.5 * free["residual_rms"]) + " (fixed within 1.5× of free)",
            ))
    else:
        rows.append(("F_thr/F_c at ν = 0.432", "≈ 0.42", "no reference density", "n/a"))

    for nu, theta, error in PAPER_EXPONENTS:
        d = nearest_density(rep, nu)
        if d is None or not d.get("power_law"):
            rows.append(("θ at ν = %.2f" % nu, fmt(theta, error, 2), "not run" if d is None else "no fit", "n/a"))
            continue
        p = d["power_law"]
        gap = abs(p["exponent"] - theta)
        rows.append((
            "θ at ν = %.2f (%s)" % (nu, nu_label(d)), fmt(theta, error, 2), fmt(p["exponent"], p["exponent_error"]),
            verdict(gap <= 2 * math.hypot(error, p["exponent_error"])) + " (within 2σ combined)",
        ))
    spreads = [(d, d["power_law"]) for d in rep.densities if d.get("power_law")]
    if spreads:
        text = ", ".join("%.1f %%" % (100 * p["exponent_variation_spread"] / abs(p["exponent"])) for d, p in spreads)
        rows.append((
            "θ change for ±5 % in F_thr", "< 5 %", text + " (" + ", ".join(d["density_label"] for d, p in spreads) + ")",
            verdict(all(p["exponent_variation_spread"] < 0.05 * abs(p["exponent"]) for d, p in spreads)),
        ))
    thresholds = [(d["volume_fraction"]["mean"], d["power_law"]["threshold_force_over_cohesion"]) for d in rep.densities if d.get("power_law")]
    thresholds.sort()
    if len(thresholds) >= 2:
        rising = all(b[1] > a[1] for a, b in zip(thresholds, thresholds[1:]))
        rows.append((
            "penetration threshold falls as ν falls", "yes",
            ", ".join("%.3f at ν = %.3f" % (t, n) for n, t in thresholds), verdict(rising),
        ))
    cn, cn2 = rep.summary["collapse"]["nu"], rep.summary["collapse"]["nu2"]
    if "all" in cn and "all" in cn2:
        rows.append((
            "F_d/ν collapse better at small forces", "yes",
            "quality %.3g (small F) vs %.3g (large F)" % (cn["small_forces"]["quality"], cn["large_forces"]["quality"]),
            verdict(cn["small_forces"]["quality"] < cn["large_forces"]["quality"]),
        ))
        rows.append((
            "ν² scaling better at large forces", "yes",
            "quality at large F: %.3g (ν²) vs %.3g (ν)" % (cn2["large_forces"]["quality"], cn["large_forces"]["quality"]),
            verdict(cn2["large_forces"]["quality"] < cn["large_forces"]["quality"]),
        ))
    else:
        rows.append(("collapse of w/w_T with ν, ν²", "small F: ν; large F: ν²", "no collapse measure", "n/a"))
    deepest = denser_penetrate_less(rep)
    if deepest:
        rows.append(deepest)
    rows.extend(extras_rows(rep))
    return rows


def relative_change(line):
    """The change of the fitted τ over the σ_v range, over the mean τ."""
    return abs(line["slope"]) * (line["normal_stress_max"] - line["normal_stress_min"]) / abs(line["shear_strength"]["mean"])


def within(a, b, ea, eb, k=2.0):
    """|a - b| <= k sigma combined; None when an error is missing."""
    if missing(ea) or missing(eb):
        return None
    return abs(a - b) <= k * math.hypot(ea, eb)


def extras_rows(rep):
    """Rows for the pull-out, the shear profiles and the drag check (docs/analysis.md section 4b)."""
    x = rep.summary.get("extras")
    if not x:
        return [("pull-out, shear, drag", "see docs/analysis.md", "not run by this study", "n/a")]
    rows = []
    p = x["pullout"]
    m = p.get("pull_force_over_drive")
    if m:
        ok = m["mean"] - 2 * (0 if missing(m["error"]) else m["error"]) <= PAPER_PULLOUT and \
            m["mean"] + 2 * (0 if missing(m["error"]) else m["error"]) >= 1.0
        w = p["pull_force_over_weight"]
        rows.append((
            "pull-out with restored cohesion, F_pull / F_d (F_d: the trapped weight)", "up to ≈ 3",
            "%s (F_pull/W_I = %s; %d of %d escaped)" % (fmt(m["mean"], m["error"]), fmt(w["mean"], w["error"], 1), p["escaped"], p["runs"]),
            verdict(ok) + " (between 1 and 3 within 2σ)",
        ))
    else:
        rows.append(("pull-out with restored cohesion", "up to ≈ 3 × weight", "no escaped pull-out", "n/a"))
    intact, collapsed = x["shear"].get("intact"), x["shear"].get("collapsed")
    if intact and collapsed:
        ri, rc = relative_change(intact), relative_change(collapsed)
        rows.append((
            "shear strength before the collapse", "depth-independent",
            "τ changes by %.0f %% over σ_v = %.3g–%.3g (collapsed: %.0f %%)" % (
                100 * ri, intact["normal_stress_min"], intact["normal_stress_max"], 100 * rc),
            verdict(ri < 0.5 * rc) + " (change below half the collapsed one)",
        ))
        ok = collapsed["slope"] > 0 and (
            abs(collapsed["intercept"]) <= 2 * collapsed["intercept_error"] if not missing(collapsed["intercept_error"])
            else abs(collapsed["intercept"]) <= 0.2 * abs(collapsed["shear_strength"]["mean"]))
        rows.append((
            "shear strength after the collapse", "Mohr–Coulomb: τ ∝ σ_v",
            "τ = %s + %s σ_v (τ/σ_v = %s)" % (fmt(collapsed["intercept"], collapsed["intercept_error"]),
                                            fmt(collapsed["slope"], collapsed["slope_error"]),
                                            fmt(collapsed["strength_over_normal_stress"]["mean"], collapsed["strength_over_normal_stress"]["error"])),
            verdict(ok) + " (slope > 0, intercept 0 within 2σ)",
        ))
        rows.append((
            "shear strength, intact over collapsed", "drastic difference",
            "%s×" % fmt(intact["shear_strength"]["mean"] / collapsed["shear_strength"]["mean"], digits=1),
            verdict(intact["shear_strength"]["mean"] > 2 * collapsed["shear_strength"]["mean"]) + " (more than 2×)",
        ))
    elif x["shear"].get("intact") is not None or x["shear"].get("collapsed") is not None:
        rows.append(("shear strength before and after the collapse", "constant, then Mohr–Coulomb", "too few tests", "n/a"))
    for d in x["drag"]:
        off, on = d["depth_weight_fraction_without"], d["depth_weight_fraction_with"]
        so, sn = d.get("average_velocity_without"), d.get("average_velocity_with")
        text = "w/w_T %s without, %s with" % (fmt(off["mean"], off["error"]), fmt(on["mean"], on["error"]))
        same = within(off["mean"], on["mean"], off["error"], on["error"])
        if so and sn:
            text += "; v_avg %s without, %s with" % (fmt(so["mean"], so["error"]), fmt(sn["mean"], sn["error"]))
            v_same = within(so["mean"], sn["mean"], so["error"], sn["error"])
            same = None if same is None or v_same is None else same and v_same
        rows.append((
            "Stokes drag on the grains at F_d/F_c = %g" % d["force_over_cohesion"], "no significant difference", text,
            verdict(same) + " (within 2σ combined; n/a for one sample)",
        ))
    return rows


def denser_penetrate_less(rep):
    """w/w_T at the largest force every density ran, densest first."""
    forces = None
    for d in rep.densities:
        mine = {number(r, "force_over_cohesion") for r in rows_of(rep.depth, d["density_label"])}
        forces = mine if forces is None else forces & mine
    if not forces or len(rep.densities) < 2:
        return None
    f = max(forces)
    depth = []
    for d in rep.densities:
        row = [r for r in rows_of(rep.depth, d["density_label"]) if number(r, "force_over_cohesion") == f][0]
        depth.append((d["volume_fraction"]["mean"], number(row, "depth_weight_fraction")))
    depth.sort(reverse=True)
    less = all(a[1] <= b[1] for a, b in zip(depth, depth[1:]))
    return (
        "denser samples penetrate less at high F_d", "yes",
        "w/w_T at F_d/F_c = %.3g: " % f + ", ".join("%.3f (ν = %.3f)" % (w, n) for n, w in depth),
        verdict(less),
    )


# ------------------------------------------------------------------------------------ index.html


def embed_png(path):
    with open(path, "rb") as f:
        return "data:image/png;base64," + base64.b64encode(f.read()).decode("ascii")


def flatten(prefix, value, out):
    if isinstance(value, dict):
        for k, v in value.items():
            flatten(prefix + "." + k if prefix else k, v, out)
    elif isinstance(value, list) and any(isinstance(v, (dict, list)) for v in value):
        for i, v in enumerate(value):
            flatten("%s[%d]" % (prefix, i), v, out)
    else:
        out.append((prefix, json.dumps(value) if not isinstance(value, str) else value))


def density_rows(rep):
    head = ("density", "ν", "runs", "seeds", "forces with plateau", "F_thr/F_c (power law)", "θ", "θ ±5 % spread",
            "θ regression σ", "F_thr/F_c (parabola, fixed)", "F_thr/F_c (parabola, free)", "vertex v*", "notes")
    rows = []
    for d in rep.densities:
        p, fx, fr = d.get("power_law"), d.get("parabola_fixed"), d.get("parabola_free")
        rows.append((
            d["density_label"], fmt(d["volume_fraction"]["mean"], d["volume_fraction"]["error"], 4), d["runs"], d["sample_seeds"],
            d["plateau_forces"],
            fmt(p["threshold_force_over_cohesion"], p["threshold_error"]) if p else "—",
            fmt(p["exponent"], p["exponent_error"]) if p else "—",
            fmt(p["exponent_variation_spread"]) if p else "—",
            fmt(p["exponent_statistical_error"]) if p else "—",
            fmt(fx["threshold_force_over_cohesion"], fx["threshold_error"]) if fx else "—",
            fmt(fr["threshold_force_over_cohesion"], fr["threshold_error"]) if fr else "—",
            fmt(fr["vertex_velocity"], fr["vertex_velocity_error"], 4) if fr else "—",
            "; ".join(list(d["notes"]) + (["F_thr on the scan edge"] if p and p["threshold_at_scan_edge"] else [])),
        ))
    return head, rows


def markdown_table(head, rows):
    def cell(c):
        return str(c).replace("|", "\\|").replace("\n", " ")
    out = ["| " + " | ".join(cell(h) for h in head) + " |", "|" + "---|" * len(head)]
    out += ["| " + " | ".join(cell(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


COMPARISON_HEAD = ("quantity", "paper", "quicksand", "agrees? (the test, in brackets)")


def write_comparison(rep):
    """REPORT_DIR/comparison.md: the side-by-side table, the fits per density and the notes, as text."""
    s = rep.summary
    lines = [
        "# The paper's numbers beside quicksand's",
        "",
        "From %s (%d runs), by scripts/plot_study.py; the same tables as index.html. Errors are the "
        "probable error over samples for averages, least-squares standard errors for fit parameters, "
        "and for θ the larger of the ±5 %% threshold spread and the regression error (docs/analysis.md)."
        % ("`%s`" % s["inputs"]["runs_csv"] if s["inputs"]["runs_csv"] else "the study's runs.csv",
           s["inputs"]["runs"]),
        "",
        markdown_table(COMPARISON_HEAD, comparison_rows(rep)),
        "",
        "## Fits per density",
        "",
        markdown_table(*density_rows(rep)),
        "",
    ]
    if s.get("notes"):
        lines += ["## Notes", ""] + ["- " + n for n in s["notes"]] + [""]
    path = os.path.join(rep.folder, "comparison.md")
    with open(path + ".tmp", "w") as f:
        f.write("\n".join(lines))
    os.replace(path + ".tmp", path)
    return path


def html_table(head, rows):
    out = ["<table>", "<tr>" + "".join("<th>%s</th>" % html.escape(str(h)) for h in head) + "</tr>"]
    for r in rows:
        out.append("<tr>" + "".join("<td>%s</td>" % html.escape(str(c)) for c in r) + "</tr>")
    out.append("</table>")
    return "\n".join(out)


STYLE = """
body { font-family: sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em; color: #222; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.9em; }
th, td { border: 1px solid #bbb; padding: 0.25em 0.5em; text-align: left; vertical-align: top; }
th { background: #eee; }
figure { margin: 1.5em 0; }
figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 0.9em; color: #444; max-width: 900px; }
code { background: #f4f4f4; padding: 0 0.2em; }
"""


def write_index(rep):
    s = rep.summary
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8"><title>quicksand study report</title>',
        "<style>%s</style></head><body>" % STYLE,
        "<h1>quicksand: reproduction of Kadau, Andrade &amp; Herrmann (2011)</h1>",
        "<p>“A micromechanical model of collapsing quicksand”, Granular Matter 13, 219 (2011). "
        "Report drawn %s from <code>%s</code> (%d runs)%s.</p>" % (
            datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
            html.escape(s["inputs"]["runs_csv"]), s["inputs"]["runs"],
            (", samples from <code>%s</code>" % html.escape(s["inputs"]["samples_csv"])) if s["inputs"].get("samples_csv") else "",
        ),
        "<h2>The paper's numbers beside quicksand's</h2>",
        "<p>Errors are the probable error over samples (σ/√(n−1)) for averages, least-squares standard "
        "errors for fit parameters, and for θ the larger of the ±5 % threshold spread and the regression "
        "error (docs/analysis.md). “Agrees” applies the test named in brackets; it is not tuned.</p>",
        html_table(COMPARISON_HEAD, comparison_rows(rep)),
        "<h2>Fits per density</h2>",
        html_table(*density_rows(rep)),
        "<h2>Figures</h2>",
    ]
    for title, png, svg, caption in rep.figures:
        parts.append(
            '<figure><h3>%s</h3><img alt="%s" src="%s"><figcaption>%s <a href="%s">SVG</a> · <a href="%s">PNG</a></figcaption></figure>'
            % (html.escape(title), html.escape(title), embed_png(png), html.escape(caption), os.path.basename(svg), os.path.basename(png))
        )
    for note in rep.notes:
        parts.append("<p><em>%s</em></p>" % html.escape(note))
    snapshots = sorted(n for n in os.listdir(rep.folder) if n.startswith("penetration") and n.endswith(".png"))
    if snapshots:
        parts.append("<h2>Penetration snapshots</h2>")
        for name in snapshots:
            parts.append(
                '<figure><img alt="%s" src="%s"><figcaption>%s</figcaption></figure>'
                % (html.escape(name), embed_png(os.path.join(rep.folder, name)), html.escape(name))
            )
    views = sorted(n for n in os.listdir(rep.folder) if n.startswith("view_") and n.endswith(".html"))
    if views:
        parts.append("<h2>One penetration per density</h2>")
        parts.append("<p>The run at the largest force of the first seed, animated: bonds, the bonds "
                     "broken since the first frame (red), the intruder (blue), force chains on request; "
                     "play, pause, or drag the slider (docs/viewer.md).</p>")
        for name in views:
            with open(os.path.join(rep.folder, name)) as f:
                page = f.read()
            label = name[len("view_"):-len(".html")]
            parts.append(
                '<figure><iframe title="density %s" srcdoc="%s" style="width:100%%;height:900px;border:0">'
                '</iframe><figcaption>density %s (<a href="%s">open alone</a>)</figcaption></figure>'
                % (html.escape(label), html.escape(page, quote=True), html.escape(label), html.escape(name))
            )
    parts.append("<h2>Parameters</h2>")
    params_path = os.path.join(rep.folder, "parameters.json")
    if os.path.exists(params_path):
        with open(params_path) as f:
            params = json.load(f)
        flat = []
        flatten("", params, flat)
        parts.append(html_table(("parameter", "value"), flat))
    else:
        parts.append("<p>No parameters.json in the report folder.</p>")
    flat = []
    flatten("", s["options"], flat)
    parts.append("<p>Analysis options:</p>" + html_table(("option", "value"), flat))
    parts.append("<h2>Raw data</h2><ul>")
    links = ["summary.json", "comparison.md", "fig2_depth.csv", "fig2_collapse.csv", "fig3_force_velocity.csv", "fig4_powerlaw.csv"]
    for extra in ("../runs.csv", "../samples.csv", "parameters.json"):
        if os.path.exists(os.path.join(rep.folder, extra)):
            links.append(extra)
    for link in links:
        parts.append('<li><a href="%s">%s</a></li>' % (link, html.escape(link)))
    parts.append("</ul>")
    if s.get("notes"):
        parts.append("<h2>Notes</h2><ul>" + "".join("<li>%s</li>" % html.escape(n) for n in s["notes"]) + "</ul>")
    parts.append("</body></html>")
    path = os.path.join(rep.folder, "index.html")
    with open(path + ".tmp", "w") as f:
        f.write("\n".join(parts) + "\n")
    os.replace(path + ".tmp", path)
    return path


def main(argv):
    if len(argv) != 2 or argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if len(argv) == 2 else 2
    rep = Report(argv[1])
    figure1(rep)
    figure2(rep)
    figure3(rep)
    figure4(rep)
    figure_traces(rep)
    figure_energy(rep)
    figure_shear(rep)
    path = write_index(rep)
    write_comparison(rep)
    print("plot_study.py: %d figures, %s" % (len(rep.figures), path))
    for note in rep.notes:
        print("plot_study.py: " + note)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
