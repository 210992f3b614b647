#include "args.h"

#include <algorithm>
#include <cmath>

#include "io/error.h"
#include "text/numbers.h"

namespace quicksand {

Args parse_args(const std::vector<std::string>& args, const std::string& command,
                const std::vector<std::string>& allowed) {
  using qs::io::InputError;
  Args out;
  const std::string who = "quicksand " + command;
  auto is_allowed = [&](const std::string& name) {
    return std::find(allowed.begin(), allowed.end(), name) != allowed.end();
  };
  bool options_end = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string arg = args[i];
    if (options_end) {
      out.positional.push_back(arg);
      continue;
    }
    if (arg == "--") {
      options_end = true;
      continue;
    }
    if (arg == "-h" || arg == "--help") {
      out.help = true;
      continue;
    }
    if (arg == "-q") arg = "--quiet";
    if (arg.size() < 2 || arg[0] != '-') {
      out.positional.push_back(arg);
      continue;
    }
    std::optional<std::string> inline_value;
    if (const std::size_t eq = arg.find('='); eq != std::string::npos && arg.starts_with("--")) {
      inline_value = arg.substr(eq + 1);
      arg = arg.substr(0, eq);
    }
    if (!is_allowed(arg)) {
      std::vector<std::string> known = allowed;
      known.push_back("--help");
      throw InputError(who + ": unknown option '" + arg + "' (" + qs::io::suggest(arg, known) +
                       ")");
    }
    const bool flag =
        arg == "--quiet" || arg == "--replace" || (arg == "--force" && command != "penetrate");
    if (flag) {
      if (inline_value) throw InputError(who + ": option '" + arg + "' takes no value");
      (arg == "--quiet" ? out.quiet : out.force) = true;
      continue;
    }
    std::string value;
    if (inline_value) {
      value = *inline_value;
    } else {
      if (i + 1 >= args.size()) throw InputError(who + ": option '" + arg + "' needs a value");
      value = args[++i];
    }
    if (arg == "--set") {
      out.sets.push_back(value);
    } else if (arg == "--out") {
      if (value.empty()) throw InputError(who + ": --out needs a folder name");
      out.out = value;
    } else if (arg == "--kill-after-step" || arg == "--interrupt-after-step") {
      const std::optional<std::int64_t> n = qs::text::parse_int(value);
      if (!n || *n < 0) {
        throw InputError(who + ": " + arg + " expects a step number >= 0, got '" + value + "'");
      }
      (arg == "--kill-after-step" ? out.kill_after_step : out.interrupt_after_step) =
          static_cast<std::uint64_t>(*n);
    } else if (arg == "--kill-rank") {
      const std::optional<std::int64_t> n = qs::text::parse_int(value);
      if (!n || *n < 0 || *n > 1000000) {
        throw InputError(who + ": --kill-rank expects a rank >= 0, got '" + value + "'");
      }
      out.kill_rank = static_cast<int>(*n);
    } else if (arg == "--seeds" || arg == "--jobs") {
      const std::optional<std::int64_t> n = qs::text::parse_int(value);
      if (!n || *n < 1 || *n > 100000) {
        throw InputError(who + ": " + arg + " expects an integer in [1, 100000], got '" + value +
                         "'");
      }
      (arg == "--seeds" ? out.seeds : out.jobs) = static_cast<int>(*n);
    } else if (arg == "--kill-after-tasks") {
      const std::optional<std::int64_t> n = qs::text::parse_int(value);
      if (!n || *n < 0 || *n > 1000000) {
        throw InputError(who + ": --kill-after-tasks expects a count >= 0, got '" + value + "'");
      }
      out.kill_after_tasks = static_cast<int>(*n);
    } else if (arg == "--preset") {
      out.preset = value;
    } else if (arg == "--force") {
      const std::optional<double> f = qs::text::parse_double(value);
      if (!f || !std::isfinite(*f) || *f <= 0.0) {
        throw InputError(who + ": --force expects the drive force over F_c, a finite number > 0, " +
                         "got '" + value + "'");
      }
      out.drive = value;
    } else if (arg == "--depths") {
      std::string list;
      std::size_t start = 0;
      while (start <= value.size()) {
        const std::size_t comma = std::min(value.find(',', start), value.size());
        const std::string item = value.substr(start, comma - start);
        const std::optional<double> f = qs::text::parse_double(item);
        if (!f || !(*f > 0.0 && *f < 1.0)) {
          throw InputError(who + ": --depths expects depth fractions in (0, 1) separated by " +
                           "commas, got '" + item + "' in '" + value + "'");
        }
        list += (list.empty() ? "" : ", ") + qs::text::format_number(*f);
        start = comma + 1;
      }
      out.depths = "[" + list + "]";
    }
  }
  return out;
}

void claim_output_folder(const std::filesystem::path& folder, bool force,
                         const std::vector<std::string>& markers) {
  namespace fs = std::filesystem;
  using qs::io::InputError;
  std::error_code ec;
  if (!fs::exists(folder, ec)) return;
  if (!fs::is_directory(folder, ec)) {
    throw InputError("--out " + folder.string() + ": exists and is not a folder");
  }
  // Temporaries of an atomic write that a kill cut short (text/files.h) are not contents.
  bool empty = true;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
    if (entry.path().extension() == ".tmp" && entry.is_regular_file(ec)) {
      fs::remove(entry.path(), ec);
    } else {
      empty = false;
    }
  }
  if (empty) return;
  bool earlier_run = false;
  for (const std::string& m : markers)
    earlier_run = earlier_run || fs::exists(folder / m, ec);
  if (!force || !earlier_run) {
    throw InputError("output folder " + folder.string() + " is not empty (" +
                     (earlier_run
                          ? "it holds an earlier run: add --replace to replace it, or choose --out"
                          : "and holds no quicksand run: choose another --out") +
                     ")");
  }
  empty_folder(folder, markers);
}

void empty_folder(const std::filesystem::path& folder, const std::vector<std::string>& markers) {
  namespace fs = std::filesystem;
  const auto is_marker = [&markers](const fs::path& p) {
    return std::find(markers.begin(), markers.end(), p.filename().string()) != markers.end();
  };
  std::vector<fs::path> entries;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder))
    entries.push_back(entry.path());
  // The markers go last: a kill part way leaves a folder that is still recognisably the command's.
  std::stable_partition(entries.begin(), entries.end(),
                        [&is_marker](const fs::path& p) { return !is_marker(p); });
  for (const fs::path& p : entries)
    fs::remove_all(p);
}

}  // namespace quicksand
