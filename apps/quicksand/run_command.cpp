// quicksand run SCENE.toml [--set KEY=VALUE ...] [--out DIR] [--force] [--quiet]
#include <filesystem>

#include "args.h"
#include "commands.h"
#include "folder_lock.h"
#include "io/error.h"
#include "io/run_files.h"
#include "runner.h"

namespace quicksand {
namespace fs = std::filesystem;

int run_command(const std::vector<std::string>& arguments) {
  std::optional<RunSetup> setup;
  RunOptions options;
  FolderLock lock;
  try {
    const Args args = parse_args(arguments, "run",
                                 {"--set", "--out", "--force", "--replace", "--quiet",
                                  "--kill-after-step", "--interrupt-after-step"});
    if (args.help) {
      print_command_help("run", stdout);
      return exit_ok;
    }
    if (args.positional.size() != 1) {
      throw qs::io::InputError(
          "quicksand run: expected one scene file (usage: quicksand run SCENE.toml "
          "[--set KEY=VALUE ...] [--out DIR]; see quicksand run --help)");
    }
    std::optional<fs::path> out;
    if (args.out) out = fs::path(*args.out);
    setup.emplace(prepare_run(args.positional[0], args.sets, out));
    // Locked before anything in it is looked at or removed (--force).
    lock = FolderLock(setup->folder);
    claim_output_folder(setup->folder, args.force, {qs::io::manifest_file});
    options.progress = detect_progress_mode(args.quiet);
    options.kill_after_step = args.kill_after_step;
    options.interrupt_after_step = args.interrupt_after_step;
    options.command_line.push_back("quicksand");
    options.command_line.push_back("run");
    options.command_line.insert(options.command_line.end(), arguments.begin(), arguments.end());
  } catch (const qs::io::InputError& e) {
    print_error(e.what());
    return exit_bad_input;
  }
  return execute_run(*setup, options);
}

}  // namespace quicksand
