// quicksand check SCENE.toml [--set KEY=VALUE ...]: validates without writing.
#include "args.h"
#include "commands.h"
#include "io/error.h"
#include "runner.h"

namespace quicksand {

int check_command(const std::vector<std::string>& arguments) {
  try {
    const Args args = parse_args(arguments, "check", {"--set"});
    if (args.help) {
      print_command_help("check", stdout);
      return exit_ok;
    }
    if (args.positional.size() != 1) {
      throw qs::io::InputError("quicksand check: expected one scene file");
    }
    const RunSetup setup = prepare_run(args.positional[0], args.sets, std::nullopt);
    const qs::io::Scene& scene = setup.scene;
    std::fputs(scene.resolved_toml.c_str(), stdout);
    std::printf("\n# %s: OK: %zu discs, %zu walls, %zu bodies, at most %llu steps of %g\n",
                scene.file.c_str(), setup.world.model().disc_count(),
                setup.world.model().walls.size(), scene.bodies.size(),
                static_cast<unsigned long long>(scene.stop.steps), scene.world.solver.dt);
    return exit_ok;
  } catch (const qs::io::InputError& e) {
    print_error(e.what());
    return exit_bad_input;
  }
}

}  // namespace quicksand
