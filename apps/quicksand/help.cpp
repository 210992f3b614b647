// Help and version texts.
#include <cstdio>

#include "commands.h"
#include "data_dir.h"
#include "io/build_info.h"
#include "io/error.h"
#include "text/message.h"

namespace quicksand {

void print_main_help(std::FILE* to) {
  std::fputs(
      "quicksand: 2D contact dynamics of cohesive granular matter\n"
      "\n"
      "usage: quicksand <command> [options]\n"
      "\n"
      "commands:\n"
      "  run SCENE.toml     run a scene into an output folder\n"
      "  resume DIR         continue an interrupted run from its last checkpoint\n"
      "  check SCENE.toml   read and check a scene without running it\n"
      "  prepare PREP.toml  prepare a living-quicksand sample (deposit, settle, tune, remove)\n"
      "  study STUDY.toml   run a study grid (samples x densities x forces) and its report\n"
      "  reproduce          the paper's study from nothing to the report (--preset "
      "quick|standard|paper)\n"
      "  penetrate DIR      push an intruder into a prepared sample with --force F (F_d / F_c)\n"
      "  pullout DIR        pull the intruder of a penetrate run out with restored cohesion\n"
      "  shear DIR          shear strength against depth, intact and collapsed sample\n"
      "  view DIR           an animated page (view.html) of a run's frames, for any browser\n"
      "  help [COMMAND]     this text, or a command's options\n"
      "\n"
      "options:\n"
      "  -h, --help         this text (after a command: that command's help)\n"
      "  --version          version, git revision and build flags\n"
      "\n"
      "Try:  quicksand run examples/settling_pile.toml --out out/pile\n"
      "      quicksand prepare examples/prepare.toml --out out/sample\n"
      "      quicksand penetrate out/sample --force 1 --out out/push\n"
      "      quicksand view out/push\n"
      "Without --out a command writes into out/NAME (NAME: its input's name; see its --help).\n"
      "Scene keys and output formats: docs/scene-format.md; experiments: docs/experiment-runs.md\n",
      to);
}

bool print_command_help(const std::string& command, std::FILE* to) {
  if (command == "run") {
    std::fputs(
        "usage: quicksand run SCENE.toml [--set KEY=VALUE ...] [--out DIR] [--force] [--quiet]\n"
        "\n"
        "Runs the scene and writes into DIR (default: the scene's output.directory, else\n"
        "out/<scene file name>):\n"
        "  series.csv           time series: time, step, energy, contacts, sweeps, ... and the\n"
        "                       position and velocity of every [[bodies]] entry\n"
        "  series.pvd, frames/  ParaView: discs and contact network per frame\n"
        "  images/              PNG snapshots coloured by output.image_field\n"
        "  checkpoint.qsc       the last checkpoint (for quicksand resume)\n"
        "  manifest.json        resolved scene, seed, version, build flags, final statistics\n"
        "The scene is checked completely before anything is written. Ctrl-C stops after the\n"
        "current step with a checkpoint; continue with quicksand resume DIR.\n"
        "\n"
        "options:\n"
        "  --set KEY=VALUE      override a scene key, e.g. --set stop.time=5\n"
        "                       --set solver.dt=0.005 --set particles.0.count=200\n"
        "                       (VALUE is TOML; a bare word is taken as a string)\n"
        "  --out DIR            output folder\n"
        "  --replace            replace an earlier run in DIR (only a folder with a manifest;\n"
        "                       --force is the same)\n"
        "  -q, --quiet          no progress display\n"
        "  --kill-after-step N  testing: kill the process (SIGKILL) right after step N\n"
        "  --interrupt-after-step N  testing: interrupt (SIGINT, as Ctrl-C) right after step N\n",
        to);
    return true;
  }
  if (command == "resume") {
    std::fputs(
        "usage: quicksand resume DIR [--quiet]\n"
        "\n"
        "Continues the run in DIR from DIR/checkpoint.qsc: a scene's (quicksand run) or an\n"
        "experiment's (penetrate, pullout, shear). Outputs written after that checkpoint\n"
        "are dropped and written again, so the folder ends exactly as an uninterrupted run\n"
        "would have left it (same state, same series.csv, same frames).\n"
        "\n"
        "options:\n"
        "  -q, --quiet          no progress display\n"
        "  --kill-after-step N  testing: kill the process (SIGKILL) right after step N\n"
        "  --interrupt-after-step N  testing: interrupt (SIGINT, as Ctrl-C) right after step N\n",
        to);
    return true;
  }
  if (command == "check") {
    std::fputs(
        "usage: quicksand check SCENE.toml [--set KEY=VALUE ...]\n"
        "\n"
        "Reads the scene, makes its discs and checks them (overlaps included), prints a\n"
        "summary and the resolved scene with every default filled in. Writes nothing.\n",
        to);
    return true;
  }
  if (command == "prepare") {
    std::fputs(
        "usage: quicksand prepare PREP.toml [--set KEY=VALUE ...] [--out DIR] [--seeds K]\n"
        "                         [--jobs N] [--force] [--quiet]\n"
        "\n"
        "Prepares a sample as docs/preparation.md says: ballistic deposition, settling with\n"
        "cohesion, the barely-stable cohesive force (1 % bracket), loose-end removal\n"
        "([removal] mode none, to_target or all), and a stability check. Writes into DIR\n"
        "(default out/<file name>):\n"
        "  sample.qsc    the sample (grains, bonds, F_c): the input of quicksand penetrate\n"
        "                and quicksand shear (DIR is their SAMPLE_DIR)\n"
        "  summary.json  volume_fraction, volume_fraction_before_removal, bond_number,\n"
        "                cohesive_force, particles, removed, seed, timings\n"
        "  fig1a.png     the maximal-density structure; fig1b.png after removal\n"
        "\n"
        "options:\n"
        "  --set KEY=VALUE  override a key, e.g. --set deposition.grains=300\n"
        "  --out DIR        output folder (new or empty, or an earlier preparation with --force)\n"
        "  --seeds K        prepare seeds seed .. seed+K-1 into DIR/seed_<s>/ and write\n"
        "                   DIR/seeds.csv and seeds.json with the ranges of the maximal and\n"
        "                   minimal volume fractions\n"
        "  --jobs N         samples prepared at once with --seeds (default: all cores)\n"
        "  --replace        replace an earlier preparation in DIR (one with a summary;\n"
        "                   --force is the same)\n"
        "  -q, --quiet      no messages\n"
        "Example: quicksand prepare examples/prepare.toml --out out/sample\n",
        to);
    return true;
  }
  if (command == "study" || command == "reproduce") {
    std::fputs(
        "usage: quicksand study STUDY.toml [--set KEY=VALUE ...] [--out DIR] [--jobs N] [-q]\n"
        "       quicksand reproduce [--preset quick|standard|paper] [--set ...] [--out DIR] "
        "[--jobs N] [-q]\n"
        "       mpirun -np K quicksand study STUDY.toml --out DIR   (a build with QS_MPI=ON)\n"
        "\n"
        "Default DIR: out/<study file name>, out/reproduce_<preset>.\n"
        "Runs the grid of docs/study.md: each seed's sample is prepared once and reduced to\n"
        "every density; every (density, seed, intruder position, force) is one penetration\n"
        "run. Runs go in parallel on --jobs threads (default: all cores) and are shared\n"
        "across MPI ranks. A killed study resumes where it stopped when started again with\n"
        "the same DIR: finished runs are kept, a half-written one is redone. DIR/inputs.json\n"
        "holds the inputs its runs were made from; a study with other inputs (only\n"
        "study.seeds may change, and densities and forces may be added at the end of\n"
        "study.densities and study.forces) is refused, naming the key. Then DIR gets\n"
        "runs.csv, samples.csv and report/ (summary.json, figure tables, PNG and SVG\n"
        "figures, index.html with one animated penetration per density). reproduce runs an\n"
        "embedded preset: quick (the default, at most 20 minutes on two cores), standard\n"
        "(three seeds, three densities, eleven forces, examples/study_standard.toml; about an\n"
        "hour on two cores) or paper (examples/study_paper.toml); their costs are in\n"
        "docs/fidelity.md. A seed whose sample cannot reach a density is left out of it.\n",
        to);
    return true;
  }
  if (command == "penetrate") {
    std::fputs(
        "usage: quicksand penetrate SAMPLE_DIR --force F [--set KEY=VALUE ...] [--out DIR]\n"
        "                           [--replace] [--quiet]\n"
        "\n"
        "Puts an intruder on the surface of the sample that quicksand prepare wrote into\n"
        "SAMPLE_DIR and drives it down with the constant force F_d = F x F_c until it rests,\n"
        "reaches the floor or penetration.max_time passes (docs/experiments.md section 2).\n"
        "Writes into DIR (default out/<sample folder name>_F<F>):\n"
        "  summary.json         force_over_cohesion, depth_weight_fraction (w/w_T),\n"
        "                       average_velocity (+ _error; null without a plateau),\n"
        "                       has_plateau, reached_floor, bonds_broken, volume_fraction, ...\n"
        "  series.csv           time, y, vy, depth_weight_fraction, bonds_broken, dt, sweeps,\n"
        "                       energy_* (the energy budget so far)\n"
        "  series.pvd, frames/  ParaView frames; images/ PNG snapshots\n"
        "  experiment.toml      every parameter, defaults included\n"
        "  checkpoint.qsc, manifest.json   (continue a killed run with quicksand resume DIR)\n"
        "\n"
        "options:\n"
        "  --force F            the drive force over the sample's F_c, a number > 0\n"
        "  --set KEY=VALUE      penetration.intruder_x, intruder_radius_factor,\n"
        "                       intruder_density_factor, force_includes_weight, max_time,\n"
        "                       rest_time, rest_speed, record_interval, fluid_viscosity, dt_max,\n"
        "                       step_fraction, floor_margin, tolerance, bond_time;\n"
        "                       output.frame_interval, image_interval, checkpoint_interval\n"
        "                       (time), image_width, image_field (docs/experiment-runs.md)\n"
        "  --out DIR            output folder\n"
        "  --replace            replace an earlier run in DIR (only a folder with a manifest)\n"
        "  -q, --quiet          no progress display\n"
        "  --kill-after-step N  testing: kill the process (SIGKILL) right after step N\n"
        "Example: quicksand penetrate out/sample --force 1.5 --set penetration.max_time=30\n",
        to);
    return true;
  }
  if (command == "pullout") {
    std::fputs(
        "usage: quicksand pullout RUN_DIR [--set KEY=VALUE ...] [--out DIR] [--replace] [-q]\n"
        "\n"
        "From the end of the penetration in RUN_DIR (a quicksand penetrate folder): releases\n"
        "the push, restores cohesion on every closed contact, relaxes, then pulls the intruder\n"
        "up with a force doubling every pullout.doubling_time until it has risen one grain\n"
        "diameter (docs/experiments.md section 3). Writes into DIR (default\n"
        "out/<run folder name>_pullout) summary.json (pull_force_over_drive,\n"
        "pull_force_over_weight, pull_force_over_cohesion, escaped, bonds_restored, ...),\n"
        "series.csv (time, force, rise), frames, images, experiment.toml, checkpoint.qsc and\n"
        "manifest.json.\n"
        "\n"
        "options:\n"
        "  --set KEY=VALUE      pullout.relax_time, start_over_weight, doubling_time,\n"
        "                       escape_distance, max_force_over_cohesion, bond_intruder,\n"
        "                       restore_cohesion (false: the control, nothing re-bonded),\n"
        "                       record_interval, dt_max, step_fraction; output.* as penetrate\n"
        "  --out DIR, --replace, -q, --kill-after-step N   as penetrate\n",
        to);
    return true;
  }
  if (command == "shear") {
    std::fputs(
        "usage: quicksand shear SAMPLE_DIR [--depths f1,f2,...] [--set KEY=VALUE ...]\n"
        "                       [--out DIR] [--replace] [--quiet]\n"
        "\n"
        "Measures the shear strength tau and the overburden sigma_v at each depth fraction\n"
        "of the sample, then collapses it (every bond cleared, relaxed to rest) and measures\n"
        "again (docs/experiments.md section 4). Writes into DIR (default out/<sample folder\n"
        "name>_shear) summary.json (intact, collapse, collapsed), series.csv (one row per\n"
        "sample and depth), the frames and images of the intact and the collapsed sample,\n"
        "experiment.toml, checkpoint.qsc (after every depth) and manifest.json.\n"
        "\n"
        "options:\n"
        "  --depths f1,f2,...   depth fractions in (0, 1) (default 0.2,0.4,0.6,0.8)\n"
        "  --set KEY=VALUE      shear.band_thickness, start_over_weight, doubling_time,\n"
        "                       failure_displacement, max_time, collapse_time, dt_max,\n"
        "                       step_fraction; output.image_width, image_field\n"
        "  --out DIR, --replace, -q\n"
        "  --kill-after-step N  testing: kill the process after N depths (the collapse counts)\n",
        to);
    return true;
  }
  if (command == "view") {
    std::fputs(
        "usage: quicksand view RUN_DIR [--out FILE] [--quiet]\n"
        "\n"
        "Writes RUN_DIR/view.html (or FILE): one self-contained page that animates the run's\n"
        "ParaView frames in any browser, offline: the discs, their bonds, the bonds broken\n"
        "since the first frame (marked red), the intruder, the force chains (a toggle), play\n"
        "and pause, a time slider and a readout of the time, w/w_T and the bonds broken.\n"
        "Works on the folder of any run with frames (run, penetrate, pullout, shear).\n",
        to);
    return true;
  }
  return false;
}

void print_version() {
  const std::filesystem::path data = data_folder();
  std::printf("quicksand %s (git %s)\nbuild: %s, %s\nflags: %s\ndata: %s\n",
              qs::io::project_version(), qs::io::git_revision(), qs::io::build_type(),
              qs::io::compiler(), qs::io::build_flags(),
              data.empty() ? "(none found beside the binary)" : data.c_str());
}

void print_error(const std::string& message) {
  // One line whatever the message quotes (a path with a line break in it).
  std::fprintf(stderr, "quicksand: error: %s\n", qs::text::one_line(message).c_str());
}

}  // namespace quicksand
