#!/usr/bin/python3
"""Fault injection for the quicksand command (docs/reliability.md).

usage: faults.py --quicksand BIN --source DIR --work DIR [--commands run,prepare,study,...]
                 [--analyze QS_ANALYZE] {kill,full-disk,hostile-paths,lock} [--kills N] [--seed S]

Each harness runs every command of COMMANDS (or the --commands subset) the same way, so a new
command is one more entry in that table:
  kill           SIGKILL at seeded random moments, then resume, until done; repeated until --kills
                 kills were made. Every result must equal the uninterrupted run's, file for file,
                 with no temporary left and no child process left behind.
  full-disk      into a tmpfs too small for the outputs: exit 1, one line naming the file; after the
                 tmpfs grows, resuming gives the uninterrupted result. Also a read-only folder, a
                 parent that is a file, and a resume into a folder gone read-only.
  hostile-paths  input and output paths with quotes, spaces, $(...), backquotes, a line break, a
                 leading dash, a percent sign and bytes that are not UTF-8: each works (the same
                 result as a plain path) or is refused with one line, and nothing is written
                 outside the output folder. Also reproduce, and qs_analyze (given --analyze) on a
                 runs table under a hostile name.
  lock           a second process on a folder in use is refused with one line; the first is
                 unharmed.
Exit status 0 when every case survived, 1 on the first failure (its reason on stderr), 77 when the
harness cannot run here (full-disk without the right to mount a tmpfs), which CTest reports as
skipped.
"""

import argparse
import ctypes
import dataclasses
import fcntl
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import time

SKIP = 77
PR_SET_CHILD_SUBREAPER = 36


class Failure(Exception):
    pass


def check(condition, message):
    if not condition:
        raise Failure(message)


# ---- The commands, one entry each ----------------------------------------------------------------


@dataclasses.dataclass
class Command:
    """How a harness drives one quicksand command into an output folder OUT (bytes paths)."""

    name: str
    start: object  # (ctx, out) -> argv: a fresh start
    resume: object  # (ctx, out) -> argv: continue an interrupted one
    resumable: object  # (out) -> bool: False when only a fresh start can continue (no checkpoint)
    # Files that hold wall-clock times or the command line: compared with these keys removed.
    json_files: tuple = ()
    # Files that differ by design between two runs, with the reason.
    skipped: tuple = ()


TIMING_KEYS = {
    "wall_seconds",
    "session_started_utc",
    "command",
    "resumed_from_step",
    "seconds",
    "seconds_settle",
    "seconds_tune",
    "seconds_total",
    "generated_utc",
}


def run_scene(ctx):
    return [
        os.fsencode(os.path.join(ctx.source, "examples", "cohesive_box_fill.toml")),
        b"--set", b"stop.steps=240",
        b"--set", b"output.checkpoint_interval=0.1",
        b"--set", b"output.frame_interval=0.1",
        b"--set", b"output.series_interval=0.02",
        b"--set", b"output.image_interval=0.3",
    ]


def prepare_spec(ctx):
    return [
        os.fsencode(os.path.join(ctx.source, "examples", "prepare.toml")),
        b"--set", b"deposition.grains=80",
        b"--set", b"deposition.width=10",
        b"--set", b"tuning.enabled=false",
        b"--set", b"removal.mode='all'",
        b"--set", b"removal.check_time=2",
    ]


def reproduce_sets():
    # The quick preset cut like the study: one sample of 60 grains, one short run, the extras off
    # (about 3 s, most of it the report's figures).
    return [
        b"--set", b"study.seeds=1",
        b"--set", b"study.densities=['max']",
        b"--set", b"study.forces=[3.0]",
        b"--set", b"penetration.max_time=1",
        b"--set", b"deposition.grains=60",
        b"--set", b"deposition.width=8",
        b"--set", b"tuning.enabled=false",
        b"--set", b"pullout.enabled=false",
        b"--set", b"shear.enabled=false",
        b"--set", b"drag.enabled=false",
    ]


def study_spec(ctx):
    # The CI study, cut to one sample of 60 grains and two short runs (about 10 s).
    return [
        os.fsencode(os.path.join(ctx.source, "tests", "study", "tiny_study.toml")),
        b"--set", b"study.densities=['max']",
        b"--set", b"study.forces=[3.0, 0.3]",
        b"--set", b"penetration.max_time=8",
        b"--set", b"deposition.grains=60",
        b"--set", b"deposition.width=8",
    ]


def sample(ctx):
    """A tiny prepared sample (60 grains, no search for F_c), made once: what penetrate and shear
    read."""
    folder = os.path.join(ctx.work, b"input_sample")
    if not os.path.exists(os.path.join(folder, b"summary.json")):
        status, _, err = run([ctx.qs, b"prepare",
                              os.fsencode(os.path.join(ctx.source, "examples", "prepare.toml")),
                              b"--set", b"deposition.grains=60", b"--set", b"deposition.width=8",
                              b"--set", b"tuning.enabled=false", b"-q", b"--out", folder])
        check(status == 0, "the input sample: %d %s" % (status, err))
    return folder


def penetration(ctx):
    """A short penetration of the sample, made once: what pullout reads."""
    folder = os.path.join(ctx.work, b"input_penetration")
    if not os.path.exists(os.path.join(folder, b"summary.json")):
        status, _, err = run(penetrate_argv(ctx, folder))
        check(status == 0, "the input penetration: %d %s" % (status, err))
    return folder


def penetrate_argv(ctx, out):
    return [ctx.qs, b"penetrate", sample(ctx), b"--force", b"3",
            b"--set", b"penetration.max_time=0.5", b"--set", b"output.frame_interval=0.05",
            b"--set", b"output.image_interval=0.25", b"--set", b"output.checkpoint_interval=0.1",
            b"--out", out, b"-q", b"--replace"]


def experiment_resumable(out):
    return os.path.exists(os.path.join(out, b"checkpoint.qsc"))


COMMANDS = [
    Command(
        name="run",
        start=lambda ctx, out: [ctx.qs, b"run", *run_scene(ctx), b"--out", out, b"-q", b"--force"],
        resume=lambda ctx, out: [ctx.qs, b"resume", out, b"-q"],
        resumable=lambda out: os.path.exists(os.path.join(out, b"checkpoint.qsc")),
        json_files=(b"manifest.json",),
        # The checkpoint records the wall time spent so far (run progress); its state is held to
        # the uninterrupted run's by the manifest's state_hash.
        skipped=(b"checkpoint.qsc",),
    ),
    Command(
        name="prepare",
        start=lambda ctx, out: [ctx.qs, b"prepare", *prepare_spec(ctx), b"--out", out, b"-q"],
        resume=lambda ctx, out: [ctx.qs, b"prepare", *prepare_spec(ctx), b"--out", out, b"-q"],
        resumable=lambda out: True,
        json_files=(b"summary.json",),
    ),
    Command(
        name="study",
        start=lambda ctx, out: [ctx.qs, b"study", *study_spec(ctx), b"--out", out, b"-q",
                                b"--jobs", b"2"],
        resume=lambda ctx, out: [ctx.qs, b"study", *study_spec(ctx), b"--out", out, b"-q",
                                 b"--jobs", b"2"],
        resumable=lambda out: True,
        json_files=(b"summary.json",),
        # The report page records the date it was made.
        skipped=(b"index.html",),
    ),
    Command(
        name="penetrate",
        start=penetrate_argv,
        resume=lambda ctx, out: [ctx.qs, b"resume", out, b"-q"],
        resumable=experiment_resumable,
        json_files=(b"manifest.json", b"summary.json"),
        # The checkpoint banks the wall time spent so far; the run's state is held to the
        # uninterrupted one's by the series, the frames and the summary.
        skipped=(b"checkpoint.qsc",),
    ),
    Command(
        name="pullout",
        start=lambda ctx, out: [ctx.qs, b"pullout", penetration(ctx),
                                b"--set", b"pullout.relax_time=1",
                                b"--set", b"pullout.start_over_weight=20",
                                b"--set", b"pullout.doubling_time=1",
                                b"--out", out, b"-q", b"--replace"],
        resume=lambda ctx, out: [ctx.qs, b"resume", out, b"-q"],
        resumable=experiment_resumable,
        json_files=(b"manifest.json", b"summary.json"),
        skipped=(b"checkpoint.qsc",),
    ),
    Command(
        name="shear",
        start=lambda ctx, out: [ctx.qs, b"shear", sample(ctx), b"--depths", b"0.3,0.7",
                                b"--set", b"shear.doubling_time=0.5",
                                b"--out", out, b"-q", b"--replace"],
        resume=lambda ctx, out: [ctx.qs, b"resume", out, b"-q"],
        resumable=experiment_resumable,
        json_files=(b"manifest.json", b"summary.json"),
        skipped=(b"checkpoint.qsc",),
    ),
]

# reproduce is the study with an embedded file: the study stands for it in the kill, full-disk and
# lock harnesses; the hostile-paths harness gives it names of its own, as it reads its command line
# with options of its own.
REPRODUCE = Command(
    name="reproduce",
    start=lambda ctx, out: [ctx.qs, b"reproduce", *reproduce_sets(), b"--out", out, b"-q",
                            b"--jobs", b"2"],
    resume=lambda ctx, out: [ctx.qs, b"reproduce", *reproduce_sets(), b"--out", out, b"-q",
                             b"--jobs", b"2"],
    resumable=lambda out: True,
    json_files=(b"summary.json",),
    skipped=(b"index.html",),
)


# ---- Running and comparing ----------------------------------------------------------------------


@dataclasses.dataclass
class Context:
    qs: bytes
    source: str
    work: bytes
    analyze: bytes = None  # qs_analyze, where given


def run(argv, cwd=None, timeout=900):
    """Runs argv (no shell); returns (status, stdout, stderr) with status 128 + n for signal n."""
    p = subprocess.run(argv, cwd=cwd, capture_output=True, timeout=timeout)
    status = p.returncode if p.returncode >= 0 else 128 - p.returncode
    return status, p.stdout, p.stderr


def one_line_error(stderr, what, prefix="quicksand: error: "):
    lines = stderr.decode("utf-8", "replace").splitlines()
    check(len(lines) == 1, "%s: expected one line on stderr, got %d: %r" % (what, len(lines), lines))
    check(lines[0].startswith(prefix), "%s: not an error line: %r" % (what, lines[0]))
    return lines[0]


def normalise_json(value):
    if isinstance(value, dict):
        return {k: normalise_json(v) for k, v in value.items() if k not in TIMING_KEYS}
    if isinstance(value, list):
        return [normalise_json(v) for v in value]
    return value


def folder_files(root):
    out = {}
    for folder, _, files in os.walk(root):
        for f in files:
            path = os.path.join(folder, f)
            out[os.path.relpath(path, root)] = path
    return out


def results(command, root):
    """{relative path: content}, with timing keys dropped from JSON files."""
    out = {}
    for rel, path in folder_files(root).items():
        name = os.path.basename(rel)
        if name in command.skipped:
            out[rel] = None  # present, content not compared
            continue
        with open(path, "rb") as f:
            data = f.read()
        if name in command.json_files:
            data = json.dumps(normalise_json(json.loads(data)), sort_keys=True).encode()
        out[rel] = data
    return out


def expect_same(command, reference, root, what):
    stray = [p for p in folder_files(root) if p.endswith(b".tmp")]
    check(not stray, "%s: temporaries left: %r" % (what, stray))
    a, b = results(command, reference), results(command, root)
    check(sorted(a) == sorted(b), "%s: other files than the uninterrupted run: missing %r, extra %r"
          % (what, sorted(set(a) - set(b)), sorted(set(b) - set(a))))
    for rel in a:
        check(a[rel] == b[rel], "%s: %r differs from the uninterrupted run's%s"
              % (what, rel, json_difference(a[rel], b[rel])))


def json_difference(a, b):
    """Where two JSON texts differ, as ' (at key: A against B)', or '' when not JSON."""
    try:
        x, y = json.loads(a), json.loads(b)
    except (TypeError, ValueError):
        return ""
    path = []
    while isinstance(x, (dict, list)) and type(x) is type(y):
        keys = sorted(x) if isinstance(x, dict) else range(len(x))
        if isinstance(x, dict) and sorted(x) != sorted(y):
            return " (at %s: keys %r against %r)" % ("/".join(path) or "top",
                                                     sorted(set(x) - set(y)), sorted(set(y) - set(x)))
        if isinstance(x, list) and len(x) != len(y):
            break
        differing = [k for k in keys if x[k] != y[k]]
        if not differing:
            break
        path.append(str(differing[0]))
        x, y = x[differing[0]], y[differing[0]]
    return " (at %s: %r against %r)" % ("/".join(path) or "top", x, y)


def uninterrupted(ctx, command, name):
    out = os.path.join(ctx.work, name)
    start = time.monotonic()
    status, _, err = run(command.start(ctx, out))
    check(status == 0, "%s: the uninterrupted run failed (%d): %s" % (command.name, status, err))
    return out, time.monotonic() - start


def reference(ctx, command):
    return uninterrupted(ctx, command, ("reference_" + command.name).encode())


def no_orphans(what):
    """With this process a child subreaper, a killed command's children become ours: each must
    be dead (a zombie to reap) within two seconds, none still running."""
    path = "/proc/self/task/%d/children" % os.getpid()
    deadline = time.monotonic() + 2.0
    while True:
        try:
            children = open(path).read().split()
        except OSError:
            return
        for pid in children:
            try:
                os.waitpid(int(pid), os.WNOHANG)
            except ChildProcessError:
                pass
        if not open(path).read().split():
            return
        if time.monotonic() > deadline:
            raise Failure("%s: child processes left running by the killed command: %s"
                          % (what, open(path).read().split()))
        time.sleep(0.02)


# ---- kill ---------------------------------------------------------------------------------------


def harness_kill(ctx, commands, args):
    rng = random.Random(args.seed)
    libc = ctypes.CDLL(None, use_errno=True)
    libc.prctl(PR_SET_CHILD_SUBREAPER, 1, 0, 0, 0)
    report = []
    for command in commands:
        ref, seconds = reference(ctx, command)
        kills = trials = 0
        while kills < args.kills:
            out = os.path.join(ctx.work, ("kill_%s_%d" % (command.name, trials)).encode())
            argv = command.start(ctx, out)
            made = 0
            while True:
                # A moment anywhere in a whole run; after 12 kills in one trial, no more, so that
                # every trial ends.
                delay = rng.uniform(0.0, 1.1 * seconds) if made < 12 else None
                p = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
                try:
                    _, err = p.communicate(timeout=delay)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.communicate()
                    made += 1
                    no_orphans("%s trial %d" % (command.name, trials))
                    argv = (command.resume(ctx, out) if command.resumable(out)
                            else command.start(ctx, out))
                    continue
                if made > 0 and p.returncode == 2 and b"holds an earlier run" in err:
                    # The last kill came after the command had written all it writes, between
                    # its last write and its exit: the folder is finished, and the same command
                    # refuses to overwrite it. Its files are held to the reference below.
                    break
                check(p.returncode == 0, "%s trial %d: exit %d after %d kills: %s"
                      % (command.name, trials, p.returncode, made, err))
                break
            expect_same(command, ref, out, "%s trial %d (%d kills)" % (command.name, trials, made))
            shutil.rmtree(out)
            kills += made
            trials += 1
        report.append("%s: %d kills in %d trials, every result identical" %
                      (command.name, kills, trials))
    return report


# ---- full disk and unwritable folders -----------------------------------------------------------


def can_mount(work):
    probe = os.path.join(work, b"mount_probe")
    os.makedirs(probe, exist_ok=True)
    ok = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", probe],
                        capture_output=True).returncode == 0
    if ok:
        subprocess.run(["umount", probe], check=True)
    os.rmdir(probe)
    return ok


class Tmpfs:
    def __init__(self, path, size, read_only=False):
        self.path = path
        os.makedirs(path, exist_ok=True)
        options = "size=%d" % size + (",ro" if read_only else "")
        subprocess.run(["mount", "-t", "tmpfs", "-o", options, "tmpfs", path], check=True)

    def remount(self, options):
        subprocess.run(["mount", "-o", "remount," + options, self.path], check=True)

    def close(self):
        subprocess.run(["umount", self.path], check=True)
        os.rmdir(self.path)


def folder_bytes(root):
    return sum(os.path.getsize(p) for p in folder_files(root).values())


def harness_full_disk(ctx, commands, args):
    if os.geteuid() != 0 or not can_mount(ctx.work):
        print("faults.py full-disk: SKIPPED: cannot mount a tmpfs here (needs root, "
              "CAP_SYS_ADMIN); the full-disk cases did not run", file=sys.stderr)
        sys.exit(SKIP)
    report = []
    for command in commands:
        ref, _ = reference(ctx, command)
        size = folder_bytes(ref)
        # Half of what the outputs need (pages of 4 KiB): the disk fills part way through.
        disk = Tmpfs(os.path.join(ctx.work, ("disk_" + command.name).encode()),
                     max(4096, size // 2 // 4096 * 4096))
        try:
            out = os.path.join(disk.path, b"out")
            status, _, err = run(command.start(ctx, out))
            check(status == 1, "%s, full disk: expected exit 1, got %d: %s"
                  % (command.name, status, err))
            line = one_line_error(err, command.name + ", full disk")
            check("No space left on device" in line and os.fsdecode(disk.path) in line,
                  "%s, full disk: the error names no file on the full disk: %s"
                  % (command.name, line))
            if command.name in ("run", "penetrate"):
                check(command.resumable(out), "%s, full disk: no checkpoint kept" % command.name)
            disk.remount("size=%d" % (4 * size + (1 << 20)))
            argv = command.resume(ctx, out) if command.resumable(out) else command.start(ctx, out)
            status, _, err = run(argv)
            check(status == 0, "%s: resuming after the disk was freed failed (%d): %s"
                  % (command.name, status, err))
            expect_same(command, ref, out, command.name + ", full disk then resumed")
        finally:
            disk.close()
        report.append("%s: full disk at %d of %d bytes: exit 1, one line naming the file; resumed, "
                      "identical" % (command.name, max(4096, size // 2 // 4096 * 4096), size))

        # A read-only file system, and a parent that is a file: one line, exit 1, nothing made.
        ro = Tmpfs(os.path.join(ctx.work, ("ro_" + command.name).encode()), 1 << 20,
                   read_only=True)
        try:
            for out, why in ((os.path.join(ro.path, b"out"), "Read-only file system"),
                             (os.path.join(ctx.work, b"a_file", b"out"), "Not a directory")):
                with open(os.path.join(ctx.work, b"a_file"), "wb") as f:
                    f.write(b"not a folder\n")
                status, _, err = run(command.start(ctx, out))
                check(status == 1, "%s into %r: expected exit 1, got %d: %s"
                      % (command.name, out, status, err))
                line = one_line_error(err, command.name + " into " + repr(out))
                check(why in line and os.fsdecode(out) in line,
                      "%s into %r: the error does not name the folder and '%s': %s"
                      % (command.name, out, why, line))
                check(not os.path.exists(out), "%s into %r: made it anyway" % (command.name, out))
        finally:
            ro.close()
        report.append("%s: read-only folder, parent a file: exit 1, one line" % command.name)
    if "run" in [c.name for c in commands]:
        report.append(resume_into_read_only(ctx))
    return report


def resume_into_read_only(ctx):
    """A run killed, its disk remounted read-only: resume fails with one line; once writable, the
    resume ends as the uninterrupted run."""
    command = [c for c in COMMANDS if c.name == "run"][0]
    ref, _ = reference(ctx, command)
    disk = Tmpfs(os.path.join(ctx.work, b"disk_ro_resume"), 64 << 20)
    try:
        out = os.path.join(disk.path, b"out")
        status, _, err = run(command.start(ctx, out) + [b"--kill-after-step", b"150"])
        check(status == 137, "run --kill-after-step: expected the kill, got %d: %s" % (status, err))
        disk.remount("ro")
        status, _, err = run(command.resume(ctx, out))
        check(status == 1, "resume into a read-only folder: expected exit 1, got %d: %s"
              % (status, err))
        line = one_line_error(err, "resume into a read-only folder")
        check("Read-only file system" in line, "resume, read-only: %s" % line)
        disk.remount("rw")
        status, _, err = run(command.resume(ctx, out))
        check(status == 0, "resume once writable: %d: %s" % (status, err))
        expect_same(command, ref, out, "run, resumed after a read-only folder")
    finally:
        disk.close()
    return "run: resume into a read-only folder: exit 1, one line; once writable, identical"


# ---- hostile paths ------------------------------------------------------------------------------

HOSTILE = [
    b"st'; touch PWNED1; echo '",
    b'"$(touch PWNED2)"',
    b"`touch PWNED3`",
    b"two  spaces and\ttab",
    b"line\nbreak",
    b"-leading-dash",
    b"100%s%n%x",
    b"\xff\xfe not utf-8 \xc3\x28",
]


def snapshot(root, skip):
    """Every path under root but those under `skip`."""
    seen = set()
    for folder, dirs, files in os.walk(root):
        if folder.startswith(skip):
            continue
        for f in dirs + files:
            path = os.path.join(folder, f)
            if not path.startswith(skip):
                seen.add(path)
    return seen


MARKERS = (b"PWNED1", b"PWNED2", b"PWNED3")


def no_marker(ctx, places, what):
    for marker in MARKERS:
        for place in (*places, ctx.work, b"/tmp", os.getcwd().encode()):
            check(not os.path.exists(os.path.join(place, marker)),
                  "%s: a part of the name ran as a command" % what)


def harness_hostile(ctx, commands, args):
    report = []
    sandbox = os.path.join(ctx.work, b"sandbox")
    os.makedirs(sandbox)
    # The study and the experiments take longer: every hostile part in one name (a leading dash
    # first), and the bytes that are not UTF-8 in another.
    few = [b"-" + b"".join(HOSTILE[:5]), HOSTILE[7]]
    for command in commands:
        names = HOSTILE if command.name in ("run", "prepare") else few
        report.append(hostile_outs(ctx, command, names, sandbox))
    report.append(hostile_outs(ctx, REPRODUCE, few, sandbox))
    report.append(hostile_inputs(ctx, sandbox))
    report.append(hostile_analyze(ctx, few, sandbox))
    return report


def hostile_outs(ctx, command, names, sandbox):
    """command --out NAME for each name, relative to its working folder."""
    ref, _ = reference(ctx, command)
    worked = refused = 0
    cwd = os.path.join(sandbox, command.name.encode())
    os.makedirs(cwd)
    for name in names:
        # Relative to the working folder, so that a leading dash leads.
        folder = os.path.join(cwd, name)
        what = "%s --out %r" % (command.name, name)
        before = snapshot(ctx.work, folder)
        status, _, err = run(command.start(ctx, name), cwd=cwd)
        if status == 0:
            expect_same(command, ref, folder, what)
            worked += 1
        else:
            one_line_error(err, what)
            check(not os.path.exists(folder), "%s refused, yet written" % what)
            refused += 1
        after = snapshot(ctx.work, folder)
        check(after == before, "%s: wrote outside its folder: %r" % (what, sorted(after - before)))
        no_marker(ctx, (cwd, sandbox), what)
    return ("%s --out: %d hostile names worked, %d refused with one line"
            % (command.name, worked, refused))


def hostile_inputs(ctx, sandbox):
    """Scene files under hostile names, resume and check with hostile folders."""
    scene = os.path.join(ctx.source, "examples", "settling_pile.toml")
    sets = [b"--set", b"stop.steps=20", b"-q"]
    cases = 0
    for name in HOSTILE:
        path = os.path.join(sandbox, b"scene " + name + b".toml")
        shutil.copy(scene, path)
        status, out, err = run([ctx.qs, b"check", b"--", path], cwd=sandbox)
        check(status == 0 and b"OK:" in out, "check -- %r: %d %s" % (path, status, err))
        folder = os.path.join(sandbox, b"in_" + name)
        status, _, err = run([ctx.qs, b"run", b"--", path, *sets, b"--out", folder], cwd=sandbox)
        # "--" ends the options: what follows is positional, so the options after it are files.
        check(status == 2, "run -- FILE --set: expected options after -- to be files: %d" % status)
        status, _, err = run([ctx.qs, b"run", *sets, b"--out", folder, b"--", path], cwd=sandbox)
        check(status == 0, "run %r: %d %s" % (path, status, err))
        status, _, err = run([ctx.qs, b"resume", folder], cwd=sandbox)
        check(status == 0, "resume %r: %d %s" % (folder, status, err))
        page = os.path.join(sandbox, b"page " + name + b".html")
        status, _, err = run([ctx.qs, b"view", folder, b"--out", page, b"-q"], cwd=sandbox)
        check(status == 0 and os.path.isfile(page), "view %r --out %r: %d %s"
              % (folder, page, status, err))
        cases += 4
    # A leading dash without "--" is an option, refused with one line.
    status, _, err = run([ctx.qs, b"run", b"-scene.toml"], cwd=sandbox)
    check(status == 2, "run -scene.toml: %d" % status)
    one_line_error(err, "run -scene.toml")
    no_marker(ctx, (sandbox,), "a scene name")
    return ("scene files, check, run, resume and view: %d cases with hostile names worked"
            % (cases + 1))


ANALYZE_INPUTS = ("runs_csv", "samples_csv")  # summary.json records the tables it read


def analyze_results(folder):
    """{file: content} of a qs_analyze report, with the paths of its inputs dropped."""
    out = {}
    for rel, path in folder_files(folder).items():
        with open(path, "rb") as f:
            data = f.read()
        if rel == b"summary.json":
            summary = json.loads(data)
            for key in ANALYZE_INPUTS:
                summary["inputs"].pop(key)
            data = json.dumps(summary, sort_keys=True).encode()
        out[rel] = data
    return out


def hostile_analyze(ctx, names, sandbox):
    """qs_analyze on the reproduce reference's runs table copied under hostile names, into
    hostile --out folders: the same report as from the plain table."""
    if ctx.analyze is None:
        return "qs_analyze: skipped (no --analyze given)"
    study = os.path.join(ctx.work, b"reference_reproduce")
    cwd = os.path.join(sandbox, b"qs_analyze")
    os.makedirs(cwd)
    # Beside the copies, as qs_analyze reads samples.csv and copies parameters.json from there.
    shutil.copy(os.path.join(study, b"runs.csv"), cwd)
    shutil.copy(os.path.join(study, b"samples.csv"), cwd)
    shutil.copy(os.path.join(study, b"report", b"parameters.json"), cwd)
    ref = os.path.join(cwd, b"reference")
    status, _, err = run([ctx.analyze, b"runs.csv", b"--out", b"reference", b"-q"], cwd=cwd)
    check(status == 0, "qs_analyze on the plain table: %d %s" % (status, err))
    expected = analyze_results(ref)
    worked = refused = 0
    for name in names:
        table = b"runs " + name + b".csv"
        shutil.copy(os.path.join(cwd, b"runs.csv"), os.path.join(cwd, table))
        what = "qs_analyze %r --out %r" % (table, name)
        folder = os.path.join(cwd, name)
        before = snapshot(ctx.work, folder)
        status, _, err = run([ctx.analyze, table, b"--out", name, b"-q"], cwd=cwd)
        if status == 0:
            check(not [p for p in folder_files(folder) if p.endswith(b".tmp")],
                  "%s: temporaries left" % what)
            got = analyze_results(folder)
            check(sorted(got) == sorted(expected), "%s: other files than from the plain table: %r"
                  % (what, sorted(set(got) ^ set(expected))))
            for rel in expected:
                check(got[rel] == expected[rel], "%s: %r differs from the plain table's"
                      % (what, rel))
            with open(os.path.join(folder, b"summary.json"), "rb") as f:
                inputs = json.loads(f.read())["inputs"]
            # Recorded as given, with the bytes that are not UTF-8 replaced.
            check(inputs["runs_csv"] == table.decode("utf-8", "replace")
                  and inputs["samples_csv"] == "samples.csv", "%s: inputs recorded as %r"
                  % (what, inputs))
            worked += 1
        else:
            one_line_error(err, what, prefix="qs_analyze: ")
            check(not os.path.exists(folder), "%s refused, yet written" % what)
            refused += 1
        after = snapshot(ctx.work, folder)
        check(after == before, "%s: wrote outside its folder: %r" % (what, sorted(after - before)))
        no_marker(ctx, (cwd, sandbox), what)
    # No "--" ends its options: a table named with a leading dash is an option, refused with one
    # line and nothing written.
    status, _, err = run([ctx.analyze, b"-runs.csv", b"--out", b"dash", b"-q"], cwd=cwd)
    check(status == 1, "qs_analyze -runs.csv: %d" % status)
    one_line_error(err, "qs_analyze -runs.csv", prefix="qs_analyze: ")
    check(not os.path.exists(os.path.join(cwd, b"dash")), "qs_analyze -runs.csv: written")
    # Inputs that cannot be read, under names with line breaks: one line, and no report.
    for argv in ([b"missing\nruns.csv", b"--out", b"gone1"],
                 [b"runs.csv", b"--samples", b"no\nsamples.csv", b"--out", b"gone2"],
                 [b"runs.csv", b"--parameters", b"no\nparameters.json", b"--out", b"gone3"]):
        what = "qs_analyze %r" % argv
        status, _, err = run([ctx.analyze, *argv, b"-q"], cwd=cwd)
        check(status == 1, "%s: %d" % (what, status))
        one_line_error(err, what, prefix="qs_analyze: ")
        check(not os.path.exists(os.path.join(cwd, argv[-1])), "%s: a report was written" % what)
    return ("qs_analyze RUNS.csv --out: %d hostile names worked, %d refused with one line; a "
            "table named with a leading dash, and three unreadable inputs with line breaks in "
            "their names, refused with one line and no report" % (worked, refused))


# ---- lock ---------------------------------------------------------------------------------------


def harness_lock(ctx, commands, args):
    report = []
    for command in commands:
        out = os.path.join(ctx.work, ("locked_" + command.name).encode())
        os.makedirs(out)
        fd = os.open(out, os.O_RDONLY | os.O_DIRECTORY)
        fcntl.flock(fd, fcntl.LOCK_EX)  # another process holds the folder
        try:
            argvs = [command.start(ctx, out)]
            if command.name in ("run", "penetrate", "pullout", "shear"):
                argvs.append([ctx.qs, b"resume", out])
            for argv in argvs:
                status, _, err = run(argv)
                check(status == 2, "%s on a locked folder: expected exit 2, got %d"
                      % (argv[1], status))
                line = one_line_error(err, "%s on a locked folder" % argv[1])
                check("in use by another quicksand process" in line, line)
                check(os.listdir(out) == [], "%s on a locked folder wrote into it" % argv[1])
        finally:
            os.close(fd)
        status, _, err = run(command.start(ctx, out))
        check(status == 0, "%s once the lock is gone: %d %s" % (command.name, status, err))
        report.append("%s: refused on a locked folder with one line; runs once it is free"
                      % command.name)
    # Two real quicksand processes: the second refuses, the first ends as if alone. The first
    # runs five times longer than the others, so that it is still running when the second starts.
    run_command = [c for c in COMMANDS if c.name == "run"][0]
    longer = [b"--set", b"stop.steps=1200"]
    ref = os.path.join(ctx.work, b"two_runs_reference")
    status, _, err = run(run_command.start(ctx, ref) + longer)
    check(status == 0, "the reference of two runs: %d %s" % (status, err))
    out = os.path.join(ctx.work, b"two_runs")
    first = subprocess.Popen(run_command.start(ctx, out) + longer, stdout=subprocess.DEVNULL,
                             stderr=subprocess.PIPE)
    while not os.path.exists(os.path.join(out, b"manifest.json")) and first.poll() is None:
        time.sleep(0.01)
    status, _, err = run(run_command.start(ctx, out))
    first_status = first.wait()
    if first_status == 0 and status == 0:
        raise Failure("two runs on one folder: the first ended before the second started; "
                      "make the first longer")
    check(status == 2, "the second run on a folder in use: expected exit 2, got %d" % status)
    one_line_error(err, "the second run")
    check(first_status == 0, "the first run: %d" % first_status)
    expect_same(run_command, ref, out, "the first of two runs on one folder")
    report.append("run: a second quicksand on a folder in use refused; the first unharmed")
    return report


# ---- main ---------------------------------------------------------------------------------------

HARNESSES = {
    "kill": harness_kill,
    "full-disk": harness_full_disk,
    "hostile-paths": harness_hostile,
    "lock": harness_lock,
}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("harness", choices=sorted(HARNESSES))
    parser.add_argument("--quicksand", required=True)
    parser.add_argument("--source", required=True)
    parser.add_argument("--work", required=True)
    parser.add_argument("--analyze", help="qs_analyze, for the hostile-paths harness")
    parser.add_argument("--commands", default=",".join(c.name for c in COMMANDS))
    parser.add_argument("--kills", type=int, default=50)
    parser.add_argument("--seed", type=int, default=15)
    args = parser.parse_args()
    names = args.commands.split(",")
    unknown = [n for n in names if n not in [c.name for c in COMMANDS]]
    if unknown:
        parser.error("unknown command(s) %s" % unknown)
    commands = [c for c in COMMANDS if c.name in names]
    work = os.fsencode(os.path.abspath(args.work))
    if os.path.exists(work):
        shutil.rmtree(work)
    os.makedirs(work)
    ctx = Context(os.fsencode(os.path.abspath(args.quicksand)), os.path.abspath(args.source), work,
                  os.fsencode(os.path.abspath(args.analyze)) if args.analyze else None)
    started = time.monotonic()
    try:
        report = HARNESSES[args.harness](ctx, commands, args)
    except Failure as failure:
        print("FAIL: %s" % failure, file=sys.stderr)
        return 1
    for line in report:
        print(line)
    print("%s: every case survived, %.0f s" % (args.harness, time.monotonic() - started))
    shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
