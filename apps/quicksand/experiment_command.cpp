// quicksand penetrate SAMPLE_DIR --force F [--set penetration.KEY=VALUE ...] [--out DIR]
// quicksand pullout RUN_DIR [--set pullout.KEY=VALUE ...] [--out DIR]
// quicksand shear SAMPLE_DIR [--depths f1,f2,...] [--set shear.KEY=VALUE ...] [--out DIR]
// Each with [--set output.KEY=VALUE ...] [--replace] [--quiet]; docs/experiment-runs.md.
#include "args.h"
#include "commands.h"
#include "experiment_run.h"
#include "folder_lock.h"
#include "io/error.h"
#include "io/run_files.h"
#include "text/numbers.h"

namespace quicksand {
namespace {

const char* source_word(ExperimentKind kind) {
  return kind == ExperimentKind::pullout ? "penetration run folder" : "sample folder";
}

int experiment_command(ExperimentKind kind, const std::vector<std::string>& arguments) {
  const std::string name = command_name(kind);
  std::optional<ExperimentSetup> setup;
  ExperimentOptions options;
  FolderLock lock;
  try {
    std::vector<std::string> allowed = {"--set", "--out", "--replace", "--quiet",
                                        "--kill-after-step"};
    if (kind == ExperimentKind::penetration) allowed.push_back("--force");
    if (kind == ExperimentKind::shear) allowed.push_back("--depths");
    const Args args = parse_args(arguments, name, allowed);
    if (args.help) {
      print_command_help(name, stdout);
      return exit_ok;
    }
    if (args.positional.size() != 1) {
      throw qs::io::InputError("quicksand " + name + ": expected one " + source_word(kind) +
                               " (see quicksand " + name + " --help)");
    }
    const std::filesystem::path source = args.positional[0];
    std::vector<std::string> overrides;
    if (args.drive) overrides.push_back("penetration.force_over_cohesion=" + *args.drive);
    if (args.depths) overrides.push_back("shear.depths=" + *args.depths);
    overrides.insert(overrides.end(), args.sets.begin(), args.sets.end());
    ExperimentSpec spec = parse_experiment_spec(kind, source, experiment_document(kind), overrides);
    std::string suffix = "_" + name;
    if (kind == ExperimentKind::penetration) {
      suffix = "_F" + qs::text::format_number(spec.penetration.force_over_cohesion);
    }
    const std::filesystem::path folder =
        args.out ? std::filesystem::path(*args.out) : default_experiment_folder(source, suffix);
    setup.emplace(prepare_experiment(std::move(spec), folder));
    lock = FolderLock(folder);  // before anything in it is looked at or removed (--replace)
    claim_output_folder(folder, args.force, {qs::io::manifest_file});
    options.progress = detect_progress_mode(args.quiet);
    options.kill_after_step = args.kill_after_step;
    options.command_line = {"quicksand", name};
    options.command_line.insert(options.command_line.end(), arguments.begin(), arguments.end());
  } catch (const qs::io::InputError& e) {
    print_error(e.what());
    return exit_bad_input;
  }
  return execute_experiment(*setup, options);
}

}  // namespace

int penetrate_command(const std::vector<std::string>& args) {
  return experiment_command(ExperimentKind::penetration, args);
}

int pullout_command(const std::vector<std::string>& args) {
  return experiment_command(ExperimentKind::pullout, args);
}

int shear_command(const std::vector<std::string>& args) {
  return experiment_command(ExperimentKind::shear, args);
}

}  // namespace quicksand
