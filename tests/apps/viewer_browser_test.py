#!/usr/bin/env python3
"""The run viewer in a real browser: `quicksand view` of a short penetration, opened in headless
Chromium (Debian's chromium). The page draws the frames it is told to (#test=...) and reports what
it drew; the test checks that the canvas is not blank, that it changes from frame to frame, that
the readout shows each frame's time, w/w_T and broken bonds as the run's files give them, and keeps
a screenshot. Without Chromium the test is skipped (exit 77, CTest's SKIP_RETURN_CODE), loudly.

usage: viewer_browser_test.py --quicksand BIN --work DIR [--source DIR]
"""
import argparse
import csv
import html
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

SKIP = 77
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"]


def chromium(args, profile):
    command = [BROWSER] + FLAGS + ["--user-data-dir=" + profile] + args
    return subprocess.run(command, capture_output=True, text=True, timeout=120)


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def main():
    global BROWSER
    parser = argparse.ArgumentParser()
    parser.add_argument("--quicksand", required=True)
    parser.add_argument("--work", required=True)
    parser.add_argument("--source", default=os.path.join(os.path.dirname(__file__), "..", ".."))
    args = parser.parse_args()
    BROWSER = shutil.which("chromium") or shutil.which("chromium-browser")
    if BROWSER is None:
        print("SKIPPED: no chromium on PATH; the viewer was not tested in a browser "
              "(install Debian's chromium: scripts/install-deps.sh --dev)")
        return SKIP

    work = args.work
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    prep = os.path.join(args.source, "examples", "prepare.toml")
    sample, run = os.path.join(work, "sample"), os.path.join(work, "run")
    subprocess.run([args.quicksand, "prepare", prep, "--set", "deposition.grains=60", "--set",
                    "deposition.width=8", "--set", "tuning.enabled=false", "-q", "--out", sample],
                   check=True)
    subprocess.run([args.quicksand, "penetrate", sample, "--force", "3", "--set",
                    "penetration.max_time=0.6", "--set", "output.frame_interval=0.05", "-q",
                    "--out", run], check=True)
    subprocess.run([args.quicksand, "view", run, "-q"], check=True)
    page = os.path.join(run, "view.html")

    # What the run's files say each frame shows.
    pvd = open(os.path.join(run, "series.pvd")).read()
    times = [float(t) for t in re.findall(r'timestep="([^"]+)" part="0"', pvd)]
    rows = list(csv.DictReader(open(os.path.join(run, "series.csv"))))
    start = float(rows[0]["time"])
    by_time = {float(r["time"]): r for r in rows}
    summary = json.load(open(os.path.join(run, "summary.json")))
    last = len(times) - 1
    if last < 5:
        fail("expected at least 6 frames, got %d" % len(times))
    frames = [0, last // 2, last]

    profile = tempfile.mkdtemp(prefix="qs_chromium_")
    try:
        done = chromium(["--virtual-time-budget=5000", "--dump-dom",
                         "file://" + page + "#test=" + ",".join(map(str, frames))], profile)
        found = re.search(r'<pre id="selftest"[^>]*>(.*?)</pre>', done.stdout, re.S)
        if done.returncode != 0 or not found:
            fail("chromium did not run the page (exit %d): %s" % (done.returncode,
                                                                  done.stderr[-2000:]))
        report = json.loads(html.unescape(found.group(1)))
        if report["frames"] != len(times):
            fail("the page has %d frames, series.pvd %d" % (report["frames"], len(times)))
        hashes = set()
        for drawn, index in zip(report["drawn"], frames):
            t = times[index]
            row = by_time.get(t)
            if row is None:
                fail("frame %d at t = %r has no row in series.csv" % (index, t))
            # Not blank: the discs cover a good part of the canvas (60 grains, 8 wide).
            if not drawn["fraction"] > 0.1:
                fail("frame %d is blank: %.3f of the canvas drawn" % (index, drawn["fraction"]))
            expected = "t = %.3f since the start" % (t - start)
            if expected not in drawn["readout"]:
                fail("frame %d: readout %r lacks %r" % (index, drawn["readout"], expected))
            w = "w/w_T = %.4f" % float(row["depth_weight_fraction"])
            if w not in drawn["readout"]:
                fail("frame %d: readout %r lacks %r" % (index, drawn["readout"], w))
            hashes.add(drawn["hash"])
            print("frame %d: t = %.3f, %.1f %% drawn, %d bonds broken, readout: %s"
                  % (index, t - start, 100 * drawn["fraction"], drawn["broken"],
                     drawn["readout"]))
        if len(hashes) != len(frames):
            fail("the canvas did not change between frames %s" % frames)
        # No bond forms (tau_bond is infinite): a bond of the first frame that is gone broke
        # after it, and every break is counted once.
        first = float(by_time[times[0]]["bonds_broken"])
        broken = report["drawn"][-1]["broken"]
        if broken != summary["bonds_broken"] - first:
            fail("the last frame marks %d broken bonds, the run broke %d after the first frame"
                 % (broken, summary["bonds_broken"] - first))
        if summary["bonds_broken"] > 0 and broken == 0:
            fail("no broken bond is marked")

        shot = os.path.join(work, "viewer_screenshot.png")
        done = chromium(["--virtual-time-budget=5000", "--window-size=1000,1000",
                         "--screenshot=" + shot, "file://" + page + "#frame=%d&forces" % last],
                        profile)
        if not os.path.exists(shot):
            fail("no screenshot: " + done.stderr[-2000:])
        import matplotlib.image
        image = matplotlib.image.imread(shot)
        drawn = (image[..., :3] < 0.98).any(axis=2).mean()
        if not drawn > 0.05:
            fail("the screenshot is blank (%.3f drawn)" % drawn)
        print("screenshot: %s (%.1f %% of it drawn)" % (shot, 100 * drawn))
    finally:
        shutil.rmtree(profile, ignore_errors=True)
    print("viewer: %d frames drawn in chromium, each different, readouts as the run's files say"
          % len(frames))
    return 0


if __name__ == "__main__":
    sys.exit(main())
