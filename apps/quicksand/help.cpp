// Help and version texts.
#include <cstdio>

#include "commands.h"
#include "io/build_info.h"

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
      "  help [COMMAND]     this text, or a command's options\n"
      "\n"
      "options:\n"
      "  -h, --help         this text (after a command: that command's help)\n"
      "  --version          version, git revision and build flags\n"
      "\n"
      "Try:  quicksand run examples/settling_pile.toml --out out/pile\n"
      "      quicksand reproduce --out out/quick\n"
      "Scene keys and output formats: docs/scene-format.md\n",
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
        "  --force              replace an earlier run in DIR (only a folder with a manifest)\n"
        "  -q, --quiet          no progress display\n"
        "  --kill-after-step N  testing: kill the process (SIGKILL) right after step N\n",
        to);
    return true;
  }
  if (command == "resume") {
    std::fputs(
        "usage: quicksand resume DIR [--quiet]\n"
        "\n"
        "Continues the run in DIR from DIR/checkpoint.qsc. Outputs written after that\n"
        "checkpoint are dropped and written again, so the folder ends exactly as an\n"
        "uninterrupted run would have left it (same state, same series.csv, same frames).\n"
        "\n"
        "options:\n"
        "  -q, --quiet          no progress display\n"
        "  --kill-after-step N  testing: kill the process (SIGKILL) right after step N\n",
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
        "(default runs/<file name>):\n"
        "  sample.qsc    the sample (grains, bonds, F_c): input of every later experiment\n"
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
        "  --force          replace an earlier preparation in DIR (one with a summary)\n"
        "  -q, --quiet      no messages\n"
        "Example: quicksand prepare examples/prepare.toml --out runs/sample\n",
        to);
    return true;
  }
  if (command == "study" || command == "reproduce") {
    std::fputs(
        "usage: quicksand study STUDY.toml [--set KEY=VALUE ...] [--out DIR] [--jobs N] [-q]\n"
        "       quicksand reproduce [--preset quick|standard|paper] [--set ...] [--out DIR] "
        "[--jobs N]\n"
        "       mpirun -np K quicksand study STUDY.toml --out DIR   (a build with QS_MPI=ON)\n"
        "\n"
        "Runs the grid of docs/study.md: each seed's sample is prepared once and reduced to\n"
        "every density; every (density, seed, intruder position, force) is one penetration\n"
        "run. Runs go in parallel on --jobs threads (default: all cores) and are shared\n"
        "across MPI ranks. A killed study resumes where it stopped when started again with\n"
        "the same DIR: finished runs are kept, a half-written one is redone. Then DIR gets\n"
        "runs.csv, samples.csv and report/ (summary.json, figure tables, PNG and SVG\n"
        "figures, index.html). reproduce runs an embedded preset: quick (the default,\n"
        "at most 20 minutes on two cores), standard (three densities, eleven forces,\n"
        "examples/study_standard.toml) or paper (examples/study_paper.toml); their\n"
        "costs are in docs/fidelity.md.\n",
        to);
    return true;
  }
  return false;
}

void print_version() {
  std::printf("quicksand %s (git %s)\nbuild: %s, %s\nflags: %s\n", qs::io::project_version(),
              qs::io::git_revision(), qs::io::build_type(), qs::io::compiler(),
              qs::io::build_flags());
}

void print_error(const std::string& message) {
  std::fprintf(stderr, "quicksand: error: %s\n", message.c_str());
}

}  // namespace quicksand
