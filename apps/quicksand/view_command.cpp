// quicksand view RUN_DIR [--out FILE] [--quiet]: the run's frames as one animated page
// (src/io/viewer.h, docs/viewer.md).
#include <filesystem>

#include "args.h"
#include "commands.h"
#include "io/error.h"
#include "io/viewer.h"
#include "text/files.h"
#include "text/message.h"

namespace quicksand {

int view_command(const std::vector<std::string>& arguments) {
  namespace fs = std::filesystem;
  try {
    const Args args = parse_args(arguments, "view", {"--out", "--quiet"});
    if (args.help) {
      print_command_help("view", stdout);
      return exit_ok;
    }
    if (args.positional.size() != 1) {
      throw qs::io::InputError(
          "quicksand view: expected one run folder (see quicksand view --help)");
    }
    const fs::path folder = args.positional[0];
    const fs::path file = args.out ? fs::path(*args.out) : folder / "view.html";
    const qs::io::ViewerRun run = qs::io::read_viewer_run(folder);
    qs::text::write_file_atomic(file, qs::io::viewer_html(run));
    if (!args.quiet) {
      std::printf("quicksand: %s: %zu frames, %zu discs; open it in a browser\n",
                  qs::text::one_line(file.string()).c_str(), run.frames.size(), run.radius.size());
    }
    return exit_ok;
  } catch (const qs::io::InputError& e) {
    print_error(e.what());
    return exit_bad_input;
  }
}

}  // namespace quicksand
