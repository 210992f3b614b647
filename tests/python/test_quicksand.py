"""The Python module quicksand (docs/python.md), run by pytest from CTest with the module of this
build on PYTHONPATH. The numbers come from the model: a free fall by the Moreau-Jean scheme, a disc
resting on a floor carries its weight, and the module gives the same bits as the command line."""
import math
import os
import subprocess
import sys

import numpy as np
import pytest

import quicksand

SOURCE = os.environ.get("QS_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BINARY = os.environ.get("QS_BINARY")
TINY = {"deposition.grains": 60, "deposition.width": 8, "tuning.enabled": False}

ONE_DISC = """
[solver]
dt = 0.01
[world]
gravity = [0, -2.0]
[[bodies]]
name = "ball"
position = [0.0, %s]
radius = 0.5
density = 2.0
[[walls]]
kind = "half_plane"
point = [0, 0]
normal = [0, 1]
[stop]
steps = 1000
"""


def scene(tmp_path, height):
    path = tmp_path / "ball.toml"
    path.write_text(ONE_DISC % height)
    return str(path)


@pytest.fixture(scope="module")
def sample(tmp_path_factory):
    folder = tmp_path_factory.mktemp("sample") / "sample"
    summary = quicksand.prepare(str(folder), overrides=TINY)
    return str(folder), summary


def test_free_fall_follows_the_scheme(tmp_path):
    # Moreau-Jean (theta = 1): v_n = -g n dt and y_n = y_0 - g dt^2 n (n + 1) / 2.
    world = quicksand.load_scene(scene(tmp_path, 10.0))
    assert world.bodies == {"ball": 0}
    assert world.gravity == (0.0, -2.0)
    n, dt, g = 25, world.dt, 2.0
    world.step(n)
    assert world.step_count == n
    assert world.time == pytest.approx(n * dt, abs=1e-12)
    assert world.velocities[0, 1] == pytest.approx(-g * n * dt, abs=1e-12)
    assert world.positions[0, 1] == pytest.approx(10.0 - g * dt * dt * n * (n + 1) / 2, abs=1e-12)
    assert world.velocities[0, 0] == 0.0


def test_views_follow_the_world_and_copies_do_not(tmp_path):
    world = quicksand.load_scene(scene(tmp_path, 10.0))
    view = world.positions
    snapshot = view.copy()
    assert view.shape == (1, 2) and view.dtype == np.float64
    assert not view.flags.writeable
    with pytest.raises(ValueError):
        view[0, 1] = 3.0
    world.step(5)
    assert view[0, 1] < snapshot[0, 1]           # the view is the world's memory
    assert snapshot[0, 1] == 10.0                # the copy is not
    assert world.radii.tolist() == [0.5]
    assert world.masses[0] == pytest.approx(2.0 * math.pi * 0.25, rel=1e-15)
    del world                                    # the view keeps the World alive
    assert view[0, 1] < 10.0


def test_a_disc_on_the_floor_carries_its_weight(tmp_path):
    world = quicksand.load_scene(scene(tmp_path, 0.5))
    world.step(50)
    contacts = world.contacts()
    assert contacts.dtype.names == ("a", "b", "wall", "normal_force", "tangential_force",
                                    "rolling_torque", "bonded", "closed")
    assert len(contacts) == 1
    c = contacts[0]
    assert (c["a"], c["b"], c["wall"]) == (0, -1, 0)
    assert bool(c["closed"]) and not bool(c["bonded"])
    weight = world.masses[0] * 2.0
    assert c["normal_force"] == pytest.approx(weight, rel=1e-6)
    assert c["tangential_force"] == pytest.approx(0.0, abs=1e-9 * weight)
    assert world.positions[0, 1] == pytest.approx(0.5, abs=1e-6)
    assert world.stats()["closed"] == 1


def test_load_scene_errors_are_value_errors(tmp_path):
    with pytest.raises(ValueError, match="cannot read"):
        quicksand.load_scene(str(tmp_path / "none.toml"))
    with pytest.raises(ValueError, match=r"unknown key 'solver.dtt' \(did you mean 'dt'\?\)"):
        quicksand.load_scene(scene(tmp_path, 1.0), ["solver.dtt=0.1"])
    with pytest.raises(ValueError, match="expected n >= 0"):
        quicksand.load_scene(scene(tmp_path, 1.0)).step(-1)


def test_prepare_writes_the_sample_and_returns_its_summary(sample):
    folder, summary = sample
    assert summary["particles"] == 60
    on_disk = quicksand.load_run(folder)["summary"]
    assert on_disk == summary
    assert 0.0 < summary["volume_fraction"] < math.pi / (2 * math.sqrt(3))
    world = quicksand.load_sample(folder)
    assert world.disc_count == 60
    with pytest.raises(ValueError, match="it holds an earlier run: add --replace"):
        quicksand.prepare(folder, overrides=TINY)


def test_penetrate_in_memory_equals_the_run_folder_and_the_command(sample, tmp_path):
    folder, prepared = sample
    settings = {"penetration.max_time": 0.5}
    memory = quicksand.penetrate(folder, force=3.0, overrides=settings)
    run = quicksand.penetrate(folder, force=3.0, overrides=settings, out=str(tmp_path / "run"))
    a, b = dict(memory["summary"]), dict(run["summary"])
    a.pop("seconds"), b.pop("seconds")
    assert a == b
    assert a["force_over_cohesion"] == 3.0
    assert a["volume_fraction"] == prepared["volume_fraction"]
    assert a["drive_force"] == 3.0 * prepared["cohesive_force"]
    series = memory["series"]
    # series.csv's columns (experiments::series_csv), the energy budget so far among them.
    assert list(series)[:7] == ["time", "y", "vy", "depth_weight_fraction", "bonds_broken", "dt",
                                "sweeps"]
    assert series["energy_drive"][-1] == a["energy"]["drive"]
    for key in series:
        assert np.array_equal(series[key], run["series"][key]), key
    assert series["depth_weight_fraction"][-1] == a["depth_weight_fraction"]
    assert np.all(np.diff(series["time"]) > 0)
    assert run["manifest"]["status"] == "complete"
    if BINARY:
        subprocess.run([BINARY, "penetrate", folder, "--force", "3", "--set",
                        "penetration.max_time=0.5", "-q", "--out", str(tmp_path / "cli")],
                       check=True)
        cli = quicksand.load_run(str(tmp_path / "cli"))
        c = dict(cli["summary"])
        c.pop("seconds")
        assert c == a
    pull = quicksand.pullout(run["path"], overrides={"pullout.relax_time": 1,
                                                     "pullout.start_over_weight": 20,
                                                     "pullout.doubling_time": 1})
    p = pull["summary"]
    assert p["pull_force_over_drive"] == p["pull_force"] / a["drive_force"]
    assert p["pull_force_over_weight"] == p["pull_force"] / a["intruder_weight"]
    page = quicksand.view(run["path"])
    assert os.path.getsize(page) > 1000


def test_penetrate_errors_are_value_errors(sample, tmp_path):
    folder, _ = sample
    for force in (-1.0, 0.0, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="force expects the drive force over F_c"):
            quicksand.penetrate(folder, force=force)
    with pytest.raises(ValueError, match="not a sample folder: no sample.qsc"):
        quicksand.penetrate(str(tmp_path), force=1.0)
    with pytest.raises(ValueError, match=r"did you mean 'max_time'\?"):
        quicksand.penetrate(folder, force=1.0, overrides=["penetration.max_tim=1"])
    with pytest.raises(ValueError, match="not a run folder"):
        quicksand.load_run(str(tmp_path))
    with pytest.raises(TypeError):
        quicksand.penetrate(folder, 1.0)  # the force is a keyword


def test_the_example_script_runs(tmp_path):
    script = os.path.join(SOURCE, "examples", "python", "penetrate.py")
    out = tmp_path / "example"
    done = subprocess.run([sys.executable, script, "--out", str(out), "--grains", "60",
                           "--width", "8", "--force", "3", "--max-time", "0.5", "--quick"],
                          capture_output=True, text=True, env=dict(os.environ))
    assert done.returncode == 0, done.stderr
    # What it prints is what the run folders hold: w/w_T and the bonds of the penetration, the
    # pull-out's F_pull / W_I.
    pen = quicksand.load_run(str(out / "penetration"))["summary"]
    pull = quicksand.load_run(str(out / "pullout"))["summary"]
    assert ("penetration at F_d/F_c = 3: w/w_T = %.4f," % pen["depth_weight_fraction"]) in done.stdout
    assert ("%d of %d bonds broken" % (pen["bonds_broken"], pen["bonds_initial"])) in done.stdout
    assert ("= %.4g W_I" % pull["pull_force_over_weight"]) in done.stdout
    image = __import__("matplotlib.image", fromlist=["imread"]).imread(str(out / "velocity.png"))
    assert (image[..., :3] < 0.99).mean() > 0.02  # something is drawn
