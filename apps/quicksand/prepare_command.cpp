// quicksand prepare PREP.toml [--set KEY=VALUE ...] [--out DIR] [--seeds K] [--jobs N] [--force]
//                             [--quiet]
// Prepares a living-quicksand sample (docs/preparation.md) and writes into DIR:
//   sample.qsc    the sample, loadable by every later experiment (a checkpoint: grains, bonds, F_c)
//   summary.json  volume fractions, Bond number, cohesive force, removed grains, seed, timings
//   fig1a.png     the maximal-density structure (bonds coloured), fig1b.png after removal
// With --seeds K it prepares K samples (seeds seed, seed+1, ...) into DIR/seed_<s>/ and writes
// DIR/seeds.csv and DIR/seeds.json with the ranges of the maximal and minimal volume fractions.
// While it works, DIR/PREPARING records its inputs: the same command run again into a folder left
// unfinished (a kill, a full disk) prepares it again from the start, and its results are the same
// bits as an uninterrupted preparation's (docs/preparation.md).
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <thread>

#include "args.h"
#include "commands.h"
#include "folder_lock.h"
#include "io/checkpoint.h"
#include "io/error.h"
#include "io/image.h"
#include "prepare_spec.h"
#include "text/csv.h"
#include "text/files.h"
#include "text/json.h"
#include "text/message.h"

namespace quicksand {
namespace fs = std::filesystem;

namespace {

struct SeedResult {
  std::uint64_t seed = 0;
  qs::prep::PrepareReport report;
  double nu_max = 0.0;        // bulk, no removal
  double nu_max_whole = 0.0;  // whole sample, no removal
  double nu_min = 0.0;        // bulk, all loose ends removed
  int removed_all = 0;
  bool ok = false;
  std::string error;
};

qs::text::Json summary_json(const PrepareSpec& spec, const SeedResult& r) {
  const qs::prep::PrepareReport& rep = r.report;
  return {{"prep_file", spec.file.string()},
          {"seed", r.seed},
          {"particles", rep.final_particles},
          {"particles_deposited", rep.grains_deposited},
          {"removed", rep.removed},
          {"volume_fraction", rep.final.bulk},
          {"volume_fraction_whole", rep.final.whole},
          {"volume_fraction_before_removal", rep.settled.bulk},
          {"volume_fraction_before_removal_whole", rep.settled.whole},
          {"volume_fraction_minimal", r.nu_min},
          {"volume_fraction_deposit", rep.deposit.bulk},
          {"surface_height", rep.final.surface_height},
          {"bond_number", rep.bond_number},
          {"cohesive_force", rep.cohesion_force},
          {"settle_bond_number", spec.params.settle_bond_number},
          {"mean_grain_weight", rep.mean_grain_weight},
          {"stability_trials", rep.trials.size()},
          {"stable_after_removal", rep.stable_after_removal},
          {"check_max_displacement", rep.check.max_displacement},
          {"settled", rep.settle.settled},
          {"seconds_settle", rep.seconds_settle},
          {"seconds_tune", rep.seconds_tune},
          {"seconds_total", rep.seconds_total}};
}

void write_sample(const fs::path& dir, const PrepareSpec& spec, const qs::World& world) {
  qs::io::Checkpoint c;
  c.scene_file = spec.file.string();
  c.scene_text = spec.text;
  c.overrides = spec.overrides;
  qs::io::write_checkpoint(dir / "sample.qsc", c, world.inputs(), world.state());
}

void write_picture(const fs::path& path, const qs::World& world,
                   const std::array<double, 4>& view) {
  qs::io::write_png(path, world, qs::io::ImageField::bonds, 900, view);
}

// Prepares one seed into `dir`. Throws on output errors.
SeedResult prepare_one(const PrepareSpec& spec, std::uint64_t seed, const fs::path& dir) {
  SeedResult r;
  r.seed = seed;
  qs::prep::PrepareParams p = spec.params;
  p.deposition.seed = seed;
  qs::World world = qs::prep::prepare_maximal(p, r.report);
  r.nu_max = r.report.settled.bulk;
  r.nu_max_whole = r.report.settled.whole;
  fs::create_directories(dir);
  const std::array<double, 4> view = qs::io::automatic_view(world);
  write_picture(dir / "fig1a.png", world, view);
  // The minimal density of this configuration, whatever the chosen removal.
  qs::World minimal = world;
  r.removed_all = qs::prep::remove_loose_ends_from(minimal, qs::prep::Removal::all, 0.0,
                                                   qs::derive_seed(seed, 0x6c6f6f7365ULL));
  r.nu_min = qs::prep::measure_volume_fraction(minimal).bulk;
  qs::prep::finish_sample(world, p, r.report);
  r.report.final_particles = static_cast<int>(world.model().disc_count());
  write_picture(dir / "fig1b.png", p.removal == qs::prep::Removal::none ? minimal : world, view);
  write_sample(dir, spec, world);
  qs::text::write_json_file(dir / "summary.json", summary_json(spec, r));
  r.ok = true;
  return r;
}

void print_result(const SeedResult& r, bool quiet) {
  if (quiet) return;
  const auto& rep = r.report;
  std::fprintf(stderr,
               "prepare: seed %llu: %d grains, volume fraction %.4f (max %.4f, min %.4f), "
               "Bo = %.1f, removed %d, stable %s, %.0f s\n",
               static_cast<unsigned long long>(r.seed), rep.final_particles, rep.final.bulk,
               r.nu_max, r.nu_min, rep.bond_number, rep.removed,
               rep.stable_after_removal ? "yes" : "NO", rep.seconds_total);
}

constexpr const char* unfinished_marker = "PREPARING";

// What makes a preparation's results: the file's text, the overrides and the number of seeds.
std::string prepare_inputs(const PrepareSpec& spec, const Args& args) {
  std::string text = "quicksand prepare\nseeds: " +
                     (args.seeds ? std::to_string(*args.seeds) : std::string("single")) + "\n";
  for (const std::string& set : spec.overrides)
    text += "--set " + set + "\n";
  return text + "file:\n" + spec.text;
}

// A folder this same preparation left unfinished is emptied, to be prepared again; any other
// folder follows the rules of claim_output_folder.
void claim_prepare_folder(const fs::path& out, const std::string& inputs, bool force) {
  std::error_code ec;
  const fs::path marker = out / unfinished_marker;
  if (fs::is_regular_file(marker, ec)) {
    std::string recorded;
    try {
      recorded = qs::text::read_file(marker);
    } catch (const std::runtime_error&) {
    }
    if (recorded == inputs) {
      empty_folder(out, {unfinished_marker});  // the marker last: it is written again at once
      return;
    }
    if (!force) {
      throw qs::io::InputError("output folder " + out.string() +
                               " holds an unfinished preparation of other inputs (add --force to "
                               "replace it, or choose another --out)");
    }
  }
  claim_output_folder(out, force, {"summary.json", "seeds.json", unfinished_marker});
}

// seeds.csv: one row per seed.
std::string seeds_csv(const std::vector<SeedResult>& results) {
  std::string csv =
      qs::text::csv_header({"seed", "volume_fraction_max", "volume_fraction_min", "volume_fraction",
                            "bond_number", "particles", "removed", "stable"});
  for (const SeedResult& r : results) {
    csv += qs::text::CsvRow()
               .number(r.seed)
               .number(r.nu_max)
               .number(r.nu_min)
               .number(r.report.final.bulk)
               .number(r.report.bond_number)
               .number(r.report.final_particles)
               .number(r.report.removed)
               .number(r.report.stable_after_removal ? 1 : 0)
               .line();
  }
  return csv;
}

// seeds.json: the ranges of the maximal and the minimal volume fraction over the seeds.
qs::text::Json seeds_json(const std::vector<SeedResult>& results) {
  double max_lo = 1, max_hi = 0, min_lo = 1, min_hi = 0;
  for (const SeedResult& r : results) {
    max_lo = std::min(max_lo, r.nu_max);
    max_hi = std::max(max_hi, r.nu_max);
    min_lo = std::min(min_lo, r.nu_min);
    min_hi = std::max(min_hi, r.nu_min);
  }
  return {{"samples", results.size()},
          {"volume_fraction_max_low", max_lo},
          {"volume_fraction_max_high", max_hi},
          {"volume_fraction_min_low", min_lo},
          {"volume_fraction_min_high", min_hi}};
}

}  // namespace

qs::text::Json prepare_sample_folder(const PrepareSpec& spec, std::uint64_t seed,
                                     const fs::path& folder) {
  return summary_json(spec, prepare_one(spec, seed, folder));
}

int prepare_command(const std::vector<std::string>& arguments) {
  PrepareSpec spec;
  Args args;
  fs::path out;
  std::string inputs;
  FolderLock lock;
  try {
    args = parse_args(arguments, "prepare",
                      {"--set", "--out", "--force", "--replace", "--quiet", "--seeds", "--jobs"});
    if (args.help) {
      print_command_help("prepare", stdout);
      return exit_ok;
    }
    if (args.positional.size() != 1) {
      throw qs::io::InputError(
          "quicksand prepare: expected one preparation file (usage: quicksand prepare PREP.toml "
          "[--set KEY=VALUE ...] [--out DIR] [--seeds K]; see quicksand prepare --help)");
    }
    spec = load_prepare_spec(args.positional[0], args.sets);
    out = args.out ? fs::path(*args.out) : fs::path("out") / spec.file.stem();
    inputs = prepare_inputs(spec, args);
    lock = FolderLock(out);  // before anything in it is looked at or removed
    claim_prepare_folder(out, inputs, args.force);
  } catch (const qs::io::InputError& e) {
    print_error(e.what());
    return exit_bad_input;
  }
  qs::text::write_file_atomic(out / unfinished_marker, inputs);

  const std::uint64_t first = spec.params.deposition.seed;
  const int count = args.seeds.value_or(1);
  const auto finished = [&out] { fs::remove(out / unfinished_marker); };
  if (count == 1 && !args.seeds) {
    const SeedResult r = prepare_one(spec, first, out);
    finished();
    print_result(r, args.quiet);
    if (!args.quiet)
      std::fprintf(stderr, "prepare: wrote %s\n", qs::text::one_line(out.string()).c_str());
    return r.report.stable_after_removal ? exit_ok : exit_failure;
  }

  std::vector<SeedResult> results(static_cast<std::size_t>(count));
  const int jobs = std::max(1, std::min(count, args.jobs.value_or(static_cast<int>(std::max(
                                                   1u, std::thread::hardware_concurrency())))));
  std::atomic<int> next{0};
  std::mutex print_mutex;
  std::vector<std::thread> workers;
  for (int w = 0; w < jobs; ++w) {
    workers.emplace_back([&] {
      for (int k = next++; k < count; k = next++) {
        const std::uint64_t seed = first + static_cast<std::uint64_t>(k);
        try {
          results[k] = prepare_one(spec, seed, out / ("seed_" + std::to_string(seed)));
        } catch (const std::exception& e) {
          results[k].seed = seed;
          results[k].error = e.what();
        }
        const std::lock_guard<std::mutex> hold(print_mutex);
        if (results[k].ok) print_result(results[k], args.quiet);
      }
    });
  }
  for (std::thread& t : workers)
    t.join();
  // One line for the first failure: the rest (a full disk fails every seed alike) are counted.
  int failed = 0;
  const SeedResult* first_failure = nullptr;
  for (const SeedResult& r : results) {
    if (r.ok) continue;
    ++failed;
    if (first_failure == nullptr) first_failure = &r;
  }
  if (first_failure != nullptr) {
    print_error("seed " + std::to_string(first_failure->seed) + ": " + first_failure->error +
                (failed > 1 ? " (and " + std::to_string(failed - 1) + " more seeds failed)" : "") +
                "; run the same command again to prepare " + out.string() + " anew");
    return exit_failure;
  }
  const qs::text::Json json = seeds_json(results);
  qs::text::write_file_atomic(out / "seeds.csv", seeds_csv(results));
  qs::text::write_json_file(out / "seeds.json", json);
  finished();
  if (!args.quiet) {
    std::fprintf(stderr, "prepare: wrote %s\n%s", qs::text::one_line(out.string()).c_str(),
                 qs::text::json_text(json).c_str());
  }
  return exit_ok;
}

}  // namespace quicksand
