#!/usr/bin/env python3
"""Prepare a small living-quicksand sample, push an intruder into it, pull it out again, and plot
the intruder's sinking speed v(t) with matplotlib.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/penetrate.py --out out/python

(after `cmake --install`, the module is on Python's path and PYTHONPATH is not needed). Writes
OUT/sample/ (as quicksand prepare), OUT/penetration/ (as quicksand penetrate), OUT/pullout/ (as
quicksand pullout) and OUT/velocity.png. docs/python.md describes the module.
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")  # files only, no window
import matplotlib.pyplot as plt  # noqa: E402

import quicksand  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", default="out/python", help="output folder (default out/python)")
    parser.add_argument("--grains", type=int, default=200, help="grains deposited (default 200)")
    parser.add_argument("--width", type=float, default=12.0, help="box width (default 12)")
    parser.add_argument("--force", type=float, default=1.0, help="F_d / F_c (default 1)")
    parser.add_argument("--max-time", type=float, default=60.0, help="time cap of the push")
    parser.add_argument("--quick", action="store_true",
                        help="seconds instead of minutes: keep the settling F_c instead of "
                             "searching the barely-stable one, relax 1 time unit before the "
                             "pull-out and start its ramp at 20 W_I, doubling every time unit")
    parser.add_argument("--replace", action="store_true", help="replace an earlier output")
    args = parser.parse_args()

    sample_dir = os.path.join(args.out, "sample")
    prepared = quicksand.prepare(
        sample_dir,
        overrides={"deposition.grains": args.grains, "deposition.width": args.width,
                   "tuning.enabled": not args.quick},
        replace=args.replace)
    print("sample: %d grains, volume fraction %.4f, F_c = %.4g (Bo = %.0f)"
          % (prepared["particles"], prepared["volume_fraction"], prepared["cohesive_force"],
             prepared["bond_number"]))

    run = quicksand.penetrate(sample_dir, force=args.force,
                              overrides={"penetration.max_time": args.max_time},
                              out=os.path.join(args.out, "penetration"), replace=args.replace)
    s = run["summary"]
    print("penetration at F_d/F_c = %g: w/w_T = %.4f, %s, %d of %d bonds broken, stop: %s"
          % (s["force_over_cohesion"], s["depth_weight_fraction"],
             "v_avg = %.4g +- %.2g" % (s["average_velocity"], s["average_velocity_error"])
             if s["has_plateau"] else "no plateau", s["bonds_broken"], s["bonds_initial"],
             s["stop"]))

    quick_pull = {"pullout.relax_time": 1, "pullout.start_over_weight": 20,
                  "pullout.doubling_time": 1}
    pull = quicksand.pullout(run["path"], overrides=quick_pull if args.quick else None,
                             out=os.path.join(args.out, "pullout"), replace=args.replace)
    p = pull["summary"]
    print("pull-out: %s at F_pull = %.4g F_d = %.4g W_I"
          % ("escaped" if p["escaped"] else "stuck", p["pull_force_over_drive"],
             p["pull_force_over_weight"]))

    series = run["series"]
    t = series["time"] - series["time"][0]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(t, -series["vy"], lw=1, label="sinking speed $-v_y$")
    if s["has_plateau"]:
        ax.axhline(s["average_velocity"], color="C3", ls="--",
                   label="plateau $v_{avg}$ = %.3g" % s["average_velocity"])
    ax.set_xlabel("time since the push began")
    ax.set_ylabel("speed (length / time; a grain is about 1 across)")
    ax.set_title("intruder at $F_d/F_c$ = %g" % s["force_over_cohesion"])
    ax.legend()
    fig.tight_layout()
    png = os.path.join(args.out, "velocity.png")
    fig.savefig(png, dpi=120)
    print("figure:", png)


if __name__ == "__main__":
    main()
