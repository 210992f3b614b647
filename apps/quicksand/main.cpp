// quicksand command line: dispatches to one command per file.
#include <cstdio>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include "commands.h"

int main(int argc, char** argv) {
  using namespace quicksand;
  std::vector<std::string> args(argv + (argc > 0 ? 1 : 0), argv + argc);
  if (args.empty()) {
    print_main_help(stderr);
    return exit_bad_input;
  }
  const std::string command = args.front();
  const std::string command_list =
      "run, resume, check, prepare, study, reproduce, penetrate, pullout, shear, view";
  args.erase(args.begin());
  try {
    if (command == "-h" || command == "--help") {
      print_main_help(stdout);
      return exit_ok;
    }
    if (command == "help") {
      if (args.empty() || args.front() == "-h" || args.front() == "--help") {
        print_main_help(stdout);
        return exit_ok;
      }
      if (print_command_help(args.front(), stdout)) return exit_ok;
      print_error("no command '" + args.front() + "' (expected " + command_list + ")");
      return exit_bad_input;
    }
    if (command == "--version" || command == "version") {
      print_version();
      return exit_ok;
    }
    if (command == "run") return run_command(args);
    if (command == "resume") return resume_command(args);
    if (command == "check") return check_command(args);
    if (command == "prepare") return prepare_command(args);
    if (command == "study") return study_command(args);
    if (command == "reproduce") return reproduce_command(args);
    if (command == "penetrate") return penetrate_command(args);
    if (command == "pullout") return pullout_command(args);
    if (command == "shear") return shear_command(args);
    if (command == "view") return view_command(args);
    print_error("unknown command '" + command + "' (expected " + command_list + " or --help)");
    return exit_bad_input;
  } catch (const std::bad_alloc&) {
    print_error("out of memory");
    return exit_failure;
  } catch (const std::exception& e) {
    print_error(e.what());
    return exit_failure;
  }
}
