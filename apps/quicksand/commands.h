// The quicksand commands. Each takes the arguments after its name and returns the exit status:
// 0 success, 1 a failure while running (e.g. a disk error), 2 bad usage or bad input.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace quicksand {

inline constexpr int exit_ok = 0;
inline constexpr int exit_failure = 1;
inline constexpr int exit_bad_input = 2;

int run_command(const std::vector<std::string>& args);
int resume_command(const std::vector<std::string>& args);
int check_command(const std::vector<std::string>& args);
int prepare_command(const std::vector<std::string>& args);
int study_command(const std::vector<std::string>& args);
int reproduce_command(const std::vector<std::string>& args);
int penetrate_command(const std::vector<std::string>& args);
int pullout_command(const std::vector<std::string>& args);
int shear_command(const std::vector<std::string>& args);
int view_command(const std::vector<std::string>& args);

// Help texts.
void print_main_help(std::FILE* to);
bool print_command_help(const std::string& command, std::FILE* to);
void print_version();

// Prints "quicksand: error: <message>" on stderr.
void print_error(const std::string& message);

}  // namespace quicksand
