// quicksand resume DIR [--quiet]: a scene's run (runner.h) or an experiment's (experiment_run.h).
#include "args.h"
#include "commands.h"
#include "experiment_run.h"
#include "folder_lock.h"
#include "io/error.h"
#include "runner.h"
#include "text/message.h"

namespace quicksand {

int resume_command(const std::vector<std::string>& arguments) {
  std::optional<RunSetup> setup;
  RunOptions options;
  FolderLock lock;
  try {
    const Args args =
        parse_args(arguments, "resume", {"--quiet", "--kill-after-step", "--interrupt-after-step"});
    if (args.help) {
      print_command_help("resume", stdout);
      return exit_ok;
    }
    if (args.positional.size() != 1) {
      throw qs::io::InputError(
          "quicksand resume: expected one run folder (usage: quicksand resume DIR)");
    }
    const std::filesystem::path folder = args.positional[0];
    std::error_code ec;
    // One process per run folder; a folder that is not there has nothing to resume (below).
    if (std::filesystem::is_directory(folder, ec)) lock = FolderLock(folder);
    if (is_experiment_folder(folder)) {
      ExperimentOptions experiment;
      experiment.progress = detect_progress_mode(args.quiet);
      experiment.kill_after_step = args.kill_after_step;
      experiment.command_line = {"quicksand", "resume"};
      experiment.command_line.insert(experiment.command_line.end(), arguments.begin(),
                                     arguments.end());
      return resume_experiment(folder, experiment);
    }
    setup.emplace(prepare_resume(folder));
    // A run stopped between its last checkpoint and its final manifest goes on below: no step is
    // left, and the complete manifest is written from the checkpoint.
    if (run_finished(*setup) && manifest_complete(folder)) {
      std::printf("quicksand: %s is complete (step %llu); nothing to resume\n",
                  qs::text::one_line(setup->folder.string()).c_str(),
                  static_cast<unsigned long long>(setup->world.state().step));
      return exit_ok;
    }
    options.progress = detect_progress_mode(args.quiet);
    options.kill_after_step = args.kill_after_step;
    options.interrupt_after_step = args.interrupt_after_step;
    options.command_line = {"quicksand", "resume"};
    options.command_line.insert(options.command_line.end(), arguments.begin(), arguments.end());
    if (options.progress != ProgressMode::quiet) {
      std::fprintf(stderr, "quicksand: resuming %s from step %llu\n",
                   qs::text::one_line(setup->folder.string()).c_str(),
                   static_cast<unsigned long long>(setup->world.state().step));
    }
  } catch (const qs::io::InputError& e) {
    print_error(e.what());
    return exit_bad_input;
  }
  return execute_run(*setup, options);
}

}  // namespace quicksand
