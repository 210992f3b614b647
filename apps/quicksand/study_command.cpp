// quicksand study STUDY.toml [--set KEY=VALUE ...] [--out DIR] [--jobs N] [--quiet]
// quicksand reproduce [--preset quick|standard|paper] [--out DIR] [--jobs N] [--quiet]
//
// Runs the study grid (docs/study.md): samples, then penetration runs, on --jobs threads (default:
// all cores) and, under mpirun, across ranks; resumes where a killed study stopped; then analyses
// (report/summary.json and figure tables) and draws the figures and report/index.html.
#include <cstdio>
#include <filesystem>
#include <thread>

#include "analysis/report.h"
#include "analysis/runs_table.h"
#include "args.h"
#include "child_process.h"
#include "commands.h"
#include "data_dir.h"
#include "folder_lock.h"
#include "io/error.h"
#include "progress.h"
#include "study_presets.h"
#include "study_spec.h"
#include "text/json.h"
#include "text/message.h"

namespace quicksand {
namespace fs = std::filesystem;

namespace {

std::string format_duration(double seconds) {
  char buffer[32];
  if (seconds < 90) {
    std::snprintf(buffer, sizeof buffer, "%.0f s", seconds);
  } else if (seconds < 5400) {
    std::snprintf(buffer, sizeof buffer, "%.0f min", seconds / 60);
  } else {
    std::snprintf(buffer, sizeof buffer, "%.1f h", seconds / 3600);
  }
  return buffer;
}

qs::text::Json parameters_json(const qs::study::StudySpec& spec, int jobs, int ranks) {
  const auto& p = spec.prepare;
  return {{"grains", p.deposition.grains},
          {"width", p.deposition.width},
          {"radius_min", p.deposition.radius_min},
          {"radius_max", p.deposition.radius_max},
          {"layers", p.deposition.layers},
          {"friction", p.friction},
          {"rolling_friction", p.rolling_friction},
          {"rolling_length", p.rolling_length},
          {"bond_moment", p.bond_moment},
          {"cohesion_range", p.cohesion_range},
          {"settle_bond_number", p.settle_bond_number},
          {"dt", p.dt},
          {"tolerance", p.tolerance},
          {"velocity_tolerance", p.velocity_tolerance},
          {"seeds", spec.seeds},
          {"first_seed", p.deposition.seed},
          {"forces", spec.forces.size()},
          {"intruder_positions", spec.intruder_x.size()},
          {"intruder_radius_factor", spec.penetration.intruder.radius_factor},
          {"intruder_density_factor", spec.penetration.intruder.density_factor},
          {"force_includes_weight", spec.penetration.force_includes_weight},
          {"jobs", jobs},
          {"ranks", ranks},
          {"study_file", spec.source_name}};
}

// The analysis and the report, on rank 0 after every run.
int write_study_report(const fs::path& out, const qs::study::StudySpec& spec, int jobs, int ranks,
                       bool quiet) {
  const fs::path report = out / "report";
  fs::create_directories(report);
  qs::text::write_json_file(report / "parameters.json", parameters_json(spec, jobs, ranks));
  const std::vector<qs::analysis::RunRecord> runs = qs::analysis::read_runs_csv(out / "runs.csv");
  const std::vector<qs::analysis::SampleRecord> samples =
      qs::analysis::read_samples_csv(out / "samples.csv");
  qs::analysis::ReportOptions options;
  qs::analysis::StudyReport r = qs::analysis::analyze_study(
      runs, std::span<const qs::analysis::SampleRecord>(samples), options);
  for (std::string& note : qs::study::densities_left_out(spec, out / "densities.csv"))
    r.notes.push_back(std::move(note));
  if (spec.extras.any()) {
    const auto table = [&](const char* name, auto read) {
      return fs::exists(out / name) ? read(out / name) : decltype(read(out / name)){};
    };
    const auto pullouts = table("pullout.csv", qs::analysis::read_pullout_csv);
    const auto shears = table("shear.csv", qs::analysis::read_shear_csv);
    const auto drags = table("drag.csv", qs::analysis::read_drag_csv);
    r.extras = qs::analysis::analyze_extras(pullouts, shears, drags);
  }
  qs::analysis::write_report(r, report);
  // Fig. 1: the first seed's maximal structure and the same with every loose end removed.
  const fs::path first = qs::study::sample_folder(out, spec.prepare.deposition.seed);
  for (const char* name : {"fig1a.png", "fig1b.png"}) {
    std::error_code ec;
    fs::copy_file(first / name, report / name, fs::copy_options::overwrite_existing, ec);
  }
  // One penetration per density, animated: the page of its viewed run, which index.html embeds.
  for (const qs::study::DensitySpec& d : spec.densities) {
    std::error_code ec;
    fs::copy_file(qs::study::viewed_run_folder(spec, out, d) / "view.html",
                  report / ("view_" + d.label + ".html"), fs::copy_options::overwrite_existing, ec);
  }
  // Figures and index.html: matplotlib from Debian, by /usr/bin/python3 (docs/decisions/0007).
  // The arguments go to the child as they are (no shell), so any folder name is safe.
  fs::path script;
  try {
    script = data_file("plot_study.py");
  } catch (const std::runtime_error& e) {
    print_error(std::string("the figures could not be drawn: ") + e.what());
    return exit_failure;
  }
  const ChildResult plot = run_child({"/usr/bin/python3", script.string(), report.string()}, quiet);
  if (plot.exit_status != 0) {
    print_error("the figures could not be drawn: " + plot.error);
    return exit_failure;
  }
  if (!quiet) {
    std::fprintf(stderr, "study: report in %s\n",
                 qs::text::one_line((report / "index.html").string()).c_str());
  }
  return exit_ok;
}

// Testing options of a study: kill after this many tasks, on this rank only (-1: every rank).
struct StudyKill {
  int after_tasks = -1;
  int rank = -1;
};

int execute_study(const qs::study::StudySpec& spec, const fs::path& out, int jobs, bool quiet,
                  StudyKill kill) {
  qs::study::Ranks ranks(nullptr, nullptr);
  qs::study::StudyOptions options;
  options.jobs = jobs;
  options.kill_after_tasks = kill.after_tasks;
  options.kill_rank = kill.rank;
  options.ranks = &ranks;
  // One study per folder, and only for the inputs its finished tasks were made from: rank 0 holds
  // the lock for every rank of its job and claims the inputs, and a job that cannot have either
  // stops on every rank.
  FolderLock lock;
  std::string lock_error;
  int lock_status = exit_ok;
  if (ranks.rank() == 0) {
    try {
      lock = FolderLock(out);
      qs::study::claim_study_inputs(out, spec);
    } catch (const qs::io::InputError& e) {  // in use by another study, or other inputs
      lock_error = e.what();
      lock_status = exit_bad_input;
    } catch (const std::runtime_error& e) {  // the folder or its inputs cannot be written
      lock_error = e.what();
      lock_status = exit_failure;
    }
  }
  if (ranks.any(lock_status != exit_ok)) {
    if (!lock_error.empty()) print_error(lock_error);
    return lock_status != exit_ok ? lock_status : exit_failure;
  }
  const bool talk = !quiet && ranks.rank() == 0;
  if (talk) {
    std::fprintf(
        stderr, "study: %d seeds x %zu densities x %zu positions x %zu forces, %d jobs%s\n",
        spec.seeds, spec.densities.size(), spec.intruder_x.size(), spec.forces.size(), jobs,
        ranks.size() > 1 ? (", " + std::to_string(ranks.size()) + " ranks").c_str() : "");
    options.progress = [](const std::string& phase, const qs::study::SweepProgress& p) {
      std::fprintf(stderr, "study: %s %d/%d done%s\n", phase.c_str(), p.done, p.total,
                   p.done < p.total && p.eta_seconds > 0
                       ? (", ETA " + format_duration(p.eta_seconds)).c_str()
                       : "");
    };
  }
  make_folder(out);
  const qs::study::StudyOutcome outcome = qs::study::run_study(spec, out, options);
  if (!outcome.failures.empty()) {
    // One line: the first failure, the others counted (a full disk fails every task alike).
    const std::size_t more = outcome.failures.size() - 1;
    print_error(outcome.failures.front() +
                (more > 0 ? " (and " + std::to_string(more) + " more tasks failed)" : "") +
                "; run the same command again to resume " + out.string());
    return exit_failure;
  }
  if (ranks.rank() != 0) return exit_ok;
  if (talk) {
    for (const std::string& note : outcome.unreached)
      std::fprintf(stderr, "study: %s\n", note.c_str());
  }
  if (talk && outcome.runs_found_complete > 0) {
    std::fprintf(stderr, "study: resumed: %d of %d runs were already complete\n",
                 outcome.runs_found_complete, outcome.runs);
  }
  return write_study_report(out, spec, jobs, ranks.size(), quiet);
}

int default_jobs() {
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

}  // namespace

int study_command(const std::vector<std::string>& arguments) {
  qs::study::StudySpec spec;
  Args args;
  try {
    args = parse_args(arguments, "study",
                      {"--set", "--out", "--jobs", "--quiet", "--kill-after-tasks", "--kill-rank"});
    if (args.help) {
      print_command_help("study", stdout);
      return exit_ok;
    }
    if (args.positional.size() != 1) {
      throw qs::io::InputError(
          "quicksand study: expected one study file (usage: quicksand study STUDY.toml "
          "[--set KEY=VALUE ...] [--out DIR] [--jobs N]; see quicksand study --help)");
    }
    spec = load_study_spec(args.positional[0], args.sets);
  } catch (const qs::io::InputError& e) {
    print_error(e.what());
    return exit_bad_input;
  }
  const fs::path out =
      args.out ? fs::path(*args.out) : fs::path("out") / fs::path(args.positional[0]).stem();
  return execute_study(spec, out, args.jobs.value_or(default_jobs()), args.quiet,
                       {args.kill_after_tasks.value_or(-1), args.kill_rank.value_or(-1)});
}

int reproduce_command(const std::vector<std::string>& arguments) {
  qs::study::StudySpec spec;
  Args args;
  std::string preset = "quick";
  try {
    args = parse_args(arguments, "reproduce", {"--preset", "--set", "--out", "--jobs", "--quiet"});
    if (args.help) {
      print_command_help("reproduce", stdout);
      return exit_ok;
    }
    if (!args.positional.empty()) {
      throw qs::io::InputError(
          "quicksand reproduce: takes no file (use --preset quick|standard|paper)");
    }
    if (args.preset) preset = *args.preset;
    const char* text = study_preset(preset);
    if (text == nullptr) {
      throw qs::io::InputError("--preset: expected 'quick', 'standard' or 'paper', got '" + preset +
                               "'");
    }
    spec = parse_study_spec(text, "preset:" + preset, args.sets);
  } catch (const qs::io::InputError& e) {
    print_error(e.what());
    return exit_bad_input;
  }
  const fs::path out = args.out ? fs::path(*args.out) : fs::path("out") / ("reproduce_" + preset);
  return execute_study(spec, out, args.jobs.value_or(default_jobs()), args.quiet, {});
}

}  // namespace quicksand
