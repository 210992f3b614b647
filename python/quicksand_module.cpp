// The Python module `quicksand` (docs/python.md): a thin layer over the C++ API and the commands'
// own code, so that a script gets the same results, files and errors as the command line. Every
// computation is C++; this file converts arguments and results, nothing else.
//
// Arrays: positions, velocities, angles, angular_velocities (the state) and radii, masses (the
// model) are read-only numpy views of the World's own memory. They follow the world as it steps,
// keep the World alive while they exist, and never need a copy to be current; take .copy() to
// keep a snapshot. contacts() builds a new structured array each call (contacts come and go).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "args.h"
#include "experiment_run.h"
#include "experiment_spec.h"
#include "io/build_info.h"
#include "io/error.h"
#include "io/viewer.h"
#include "prepare_spec.h"
#include "qs/experiments/penetration.h"
#include "qs/world.h"
#include "runner.h"
#include "text/csv.h"
#include "text/files.h"
#include "text/json.h"

namespace py = pybind11;
namespace fs = std::filesystem;
namespace ex = qs::experiments;

namespace {

static_assert(sizeof(qs::Vec2) == 2 * sizeof(double) && std::is_standard_layout_v<qs::Vec2>,
              "positions are shown as (discs x 2) arrays of doubles");

// One row of World.contacts().
struct ContactRecord {
  std::int64_t a;           // disc
  std::int64_t b;           // disc, or -1 for a wall
  std::int64_t wall;        // wall index, or -1 for a disc pair
  double normal_force;      // R_n (force), > 0 repulsive
  double tangential_force;  // R_t (force)
  double rolling_torque;    // M (force length)
  bool bonded;
  bool closed;  // closed in the last step (qs::is_closed)
};

// A World and where it came from.
struct PyWorld {
  qs::World world;
  std::vector<std::string> body_names;
  std::vector<int> body_index;
};

// A C++ error as a Python one: bad input is a ValueError, the rest a RuntimeError.
template <class F>
auto translate(F&& f) {
  try {
    return f();
  } catch (const qs::io::InputError& e) {
    throw py::value_error(e.what());
  }
}

py::object to_python(const qs::text::Json& j) {
  switch (j.type()) {
    case qs::text::Json::value_t::null:
      return py::none();
    case qs::text::Json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case qs::text::Json::value_t::number_integer:
      return py::int_(j.get<std::int64_t>());
    case qs::text::Json::value_t::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case qs::text::Json::value_t::number_float:
      return py::float_(j.get<double>());
    case qs::text::Json::value_t::string:
      return py::str(j.get<std::string>());
    case qs::text::Json::value_t::array: {
      py::list list;
      for (const qs::text::Json& item : j)
        list.append(to_python(item));
      return list;
    }
    default: {
      py::dict dict;
      for (const auto& [key, value] : j.items())
        dict[py::str(key)] = to_python(value);
      return dict;
    }
  }
}

// A CSV table (the project's CSV rule) as {column: numpy array of float}; an empty or non-numeric
// field is NaN.
py::dict table_arrays(const std::string& csv, const std::string& name) {
  std::vector<qs::text::CsvRecord> rows;
  try {
    rows = qs::text::read_csv(csv);
  } catch (const qs::text::CsvSyntaxError& e) {
    throw py::value_error(name + ":" + std::to_string(e.line) + ": " + e.what());
  }
  py::dict out;
  if (rows.empty()) return out;
  const std::vector<std::string>& head = rows.front().fields;
  for (std::size_t c = 0; c < head.size(); ++c) {
    py::array_t<double> column(static_cast<py::ssize_t>(rows.size() - 1));
    double* v = column.mutable_data();
    for (std::size_t r = 1; r < rows.size(); ++r) {
      const std::vector<std::string>& f = rows[r].fields;
      const std::optional<double> x =
          c < f.size() ? qs::text::parse_double(f[c]) : std::optional<double>();
      v[r - 1] = x ? *x : std::nan("");
    }
    out[py::str(head[c])] = column;
  }
  return out;
}

py::object read_json_or_none(const fs::path& file) {
  std::error_code ec;
  if (!fs::exists(file, ec)) return py::none();
  return to_python(qs::text::parse_json(qs::text::read_file(file), file.string()));
}

// A read-only view of `count` x `columns` doubles at `data`, owned by `owner`.
py::array view(const py::object& owner, const void* data, std::size_t count, std::size_t columns,
               std::size_t stride) {
  static const double empty = 0.0;
  std::vector<py::ssize_t> shape = {static_cast<py::ssize_t>(count)};
  std::vector<py::ssize_t> strides = {static_cast<py::ssize_t>(stride)};
  if (columns > 1) {
    shape.push_back(static_cast<py::ssize_t>(columns));
    strides.push_back(sizeof(double));
  }
  py::array a(py::dtype::of<double>(), shape, strides,
              count > 0 ? static_cast<const double*>(data) : &empty, owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

PyWorld& self_of(const py::object& self) {
  return self.cast<PyWorld&>();
}

py::array contacts(const PyWorld& w) {
  const std::vector<qs::ContactMemory>& list = w.world.state().contacts;
  py::array_t<ContactRecord> out(static_cast<py::ssize_t>(list.size()));
  ContactRecord* rows = out.mutable_data();
  for (std::size_t k = 0; k < list.size(); ++k) {
    const qs::ContactMemory& c = list[k];
    const bool wall = c.with_wall();
    const auto wall_index = static_cast<std::int64_t>(c.b & ~qs::ContactMemory::wall_flag);
    rows[k] = {static_cast<std::int64_t>(c.a),
               wall ? -1 : static_cast<std::int64_t>(c.b),
               wall ? wall_index : -1,
               c.normal_force,
               c.tangential_force,
               c.rolling_torque,
               c.bonded != 0,
               qs::is_closed(c)};
  }
  return out;
}

py::dict stats(const PyWorld& w) {
  const qs::StepStats& s = w.world.last_stats();
  py::dict d;
  d["sweeps"] = s.sweeps;
  d["residual"] = s.residual;
  d["hit_cap"] = s.hit_cap;
  d["candidates"] = s.candidates;
  d["closed"] = s.closed;
  d["bonds_formed"] = s.bonds_formed;
  d["bonds_broken"] = s.bonds_broken;
  d["max_overlap"] = s.max_overlap;
  d["kinetic_energy"] = s.kinetic_energy;
  return d;
}

std::vector<std::string> as_overrides(const py::object& overrides) {
  std::vector<std::string> out;
  if (overrides.is_none()) return out;
  if (py::isinstance<py::dict>(overrides)) {
    for (const auto& [key, value] : overrides.cast<py::dict>()) {
      const std::string v = py::isinstance<py::str>(value) ? value.cast<std::string>()
                                                           : py::str(value).cast<std::string>();
      std::string text = v;
      if (py::isinstance<py::bool_>(value)) text = value.cast<bool>() ? "true" : "false";
      out.push_back(key.cast<std::string>() + "=" + text);
    }
    return out;
  }
  for (const py::handle item : overrides)
    out.push_back(item.cast<std::string>());
  return out;
}

// The commands catch SIGINT to checkpoint; a script keeps Python's own handlers.
class KeepSignalHandlers {
 public:
  KeepSignalHandlers() {
    sigaction(SIGINT, nullptr, &int_);
    sigaction(SIGTERM, nullptr, &term_);
  }
  ~KeepSignalHandlers() {
    sigaction(SIGINT, &int_, nullptr);
    sigaction(SIGTERM, &term_, nullptr);
  }
  KeepSignalHandlers(const KeepSignalHandlers&) = delete;
  KeepSignalHandlers& operator=(const KeepSignalHandlers&) = delete;

 private:
  struct sigaction int_ {};
  struct sigaction term_ {};
};

// Runs an experiment into `out` as its command does (quietly) and returns load_run(out).
int run_into(quicksand::ExperimentSpec spec, const fs::path& out, bool replace) {
  std::optional<quicksand::ExperimentSetup> setup;
  translate([&] {
    setup.emplace(quicksand::prepare_experiment(std::move(spec), out));
    quicksand::claim_output_folder(out, replace, {"manifest.json"});
    return 0;
  });
  quicksand::ExperimentOptions options;
  options.progress = quicksand::ProgressMode::quiet;
  options.command_line = {"python", "quicksand"};
  int status = 0;
  {
    const KeepSignalHandlers keep;
    const py::gil_scoped_release release;
    status = quicksand::execute_experiment(*setup, options);
  }
  if (status != 0) throw std::runtime_error(out.string() + ": the run failed");
  return status;
}

py::dict load_run(const fs::path& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    throw py::value_error(folder.string() + ": not a folder (expected a quicksand run folder)");
  }
  py::dict run;
  run["path"] = folder;
  run["summary"] = read_json_or_none(folder / "summary.json");
  run["manifest"] = read_json_or_none(folder / "manifest.json");
  if (run["summary"].is_none() && run["manifest"].is_none()) {
    throw py::value_error(folder.string() +
                          ": not a run folder (no summary.json, no manifest.json)");
  }
  const fs::path series = folder / "series.csv";
  run["series"] = fs::exists(series, ec)
                      ? table_arrays(qs::text::read_file(series), series.string())
                      : py::dict();
  return run;
}

quicksand::ExperimentSpec experiment_spec(quicksand::ExperimentKind kind, const fs::path& source,
                                          std::vector<std::string> overrides) {
  return translate([&] {
    return quicksand::parse_experiment_spec(kind, source, quicksand::experiment_document(kind),
                                            overrides);
  });
}

py::dict penetrate(const fs::path& sample, double force, const py::object& overrides,
                   const std::optional<fs::path>& out, bool replace) {
  if (!std::isfinite(force) || force <= 0.0) {
    throw py::value_error(
        "penetrate: force expects the drive force over F_c, a finite number "
        "> 0, got " +
        qs::text::format_number(force));
  }
  std::vector<std::string> sets = {"penetration.force_over_cohesion=" +
                                   qs::text::format_number(force)};
  for (const std::string& s : as_overrides(overrides))
    sets.push_back(s);
  quicksand::ExperimentSpec spec =
      experiment_spec(quicksand::ExperimentKind::penetration, sample, sets);
  if (out) {
    run_into(std::move(spec), *out, replace);
    return load_run(*out);
  }
  const qs::World world = translate([&] { return quicksand::load_sample(sample); });
  std::optional<ex::PenetrationResult> result;
  {
    const py::gil_scoped_release release;
    result = ex::run_penetration(world, spec.penetration);
  }
  py::dict d;
  d["path"] = py::none();
  d["summary"] = to_python(quicksand::penetration_run_summary(spec, *result));
  d["series"] = table_arrays(ex::series_csv(*result), "series");
  return d;
}

py::dict pullout(const fs::path& run, const py::object& overrides,
                 const std::optional<fs::path>& out, bool replace) {
  quicksand::ExperimentSpec spec =
      experiment_spec(quicksand::ExperimentKind::pullout, run, as_overrides(overrides));
  if (out) {
    run_into(std::move(spec), *out, replace);
    return load_run(*out);
  }
  const ex::PenetrationResult pen = translate([&] { return quicksand::load_penetration(run); });
  std::optional<ex::PulloutResult> result;
  {
    const py::gil_scoped_release release;
    result = ex::run_pullout(pen, spec.pullout);
  }
  py::dict d;
  d["path"] = py::none();
  d["summary"] = to_python(quicksand::pullout_run_summary(spec, *result, pen.force_over_cohesion));
  d["series"] = table_arrays(ex::series_csv(*result), "series");
  return d;
}

py::dict shear(const fs::path& sample, const std::optional<std::vector<double>>& depths,
               const py::object& overrides, const fs::path& out, bool replace) {
  std::vector<std::string> sets;
  if (depths) {
    std::string list;
    for (const double f : *depths)
      list += (list.empty() ? "" : ", ") + qs::text::format_number(f);
    sets.push_back("shear.depths=[" + list + "]");
  }
  for (const std::string& s : as_overrides(overrides))
    sets.push_back(s);
  run_into(experiment_spec(quicksand::ExperimentKind::shear, sample, sets), out, replace);
  return load_run(out);
}

py::object prepare(const fs::path& out, const std::optional<fs::path>& file,
                   const py::object& overrides, bool replace) {
  const std::vector<std::string> sets = as_overrides(overrides);
  const quicksand::PrepareSpec spec = translate([&] {
    quicksand::PrepareSpec s = file ? quicksand::load_prepare_spec(*file, sets)
                                    : quicksand::parse_prepare_spec("", "defaults", sets);
    quicksand::claim_output_folder(out, replace, {"summary.json", "seeds.json"});
    return s;
  });
  qs::text::Json summary;
  {
    const py::gil_scoped_release release;
    summary = quicksand::prepare_sample_folder(spec, spec.params.deposition.seed, out);
  }
  return to_python(summary);
}

void init_world(py::module_& module) {
  PYBIND11_NUMPY_DTYPE(ContactRecord, a, b, wall, normal_force, tangential_force, rolling_torque,
                       bonded, closed);
  py::class_<PyWorld> world(module, "World",
                            "A quicksand World: the model (discs, walls, material, solver), the "
                            "state and the last step's contacts (docs/python.md).");
  world
      .def(
          "step",
          [](PyWorld& w, long n) {
            if (n < 0) throw py::value_error("step: expected n >= 0, got " + std::to_string(n));
            const py::gil_scoped_release release;
            for (long k = 0; k < n; ++k)
              w.world.step();
          },
          py::arg("n") = 1, "Advances n time steps.")
      .def_property_readonly(
          "positions",
          [](const py::object& self) {
            const auto& s = self_of(self).world.state();
            return view(self, s.position.data(), s.position.size(), 2, sizeof(qs::Vec2));
          },
          "(discs x 2) disc centres (length): a read-only view that follows the world")
      .def_property_readonly(
          "velocities",
          [](const py::object& self) {
            const auto& s = self_of(self).world.state();
            return view(self, s.velocity.data(), s.velocity.size(), 2, sizeof(qs::Vec2));
          },
          "(discs x 2) velocities (length / time): a read-only view")
      .def_property_readonly(
          "angles",
          [](const py::object& self) {
            const auto& s = self_of(self).world.state();
            return view(self, s.angle.data(), s.angle.size(), 1, sizeof(double));
          },
          "(discs,) angles (rad): a read-only view")
      .def_property_readonly(
          "angular_velocities",
          [](const py::object& self) {
            const auto& s = self_of(self).world.state();
            return view(self, s.angular_velocity.data(), s.angular_velocity.size(), 1,
                        sizeof(double));
          },
          "(discs,) angular velocities (rad / time): a read-only view")
      .def_property_readonly(
          "radii",
          [](const py::object& self) {
            const auto& m = self_of(self).world.model();
            return view(self, m.radius.data(), m.radius.size(), 1, sizeof(double));
          },
          "(discs,) radii (length): a read-only view")
      .def_property_readonly(
          "masses",
          [](const py::object& self) {
            const auto& m = self_of(self).world.model();
            return view(self, m.mass.data(), m.mass.size(), 1, sizeof(double));
          },
          "(discs,) masses: a read-only view")
      .def(
          "contacts", [](const PyWorld& w) { return contacts(w); },
          "The contact memory as a new structured array: a, b (-1 for a wall), wall (-1 for a "
          "disc pair), normal_force, tangential_force, rolling_torque, bonded, closed.")
      .def(
          "stats", [](const PyWorld& w) { return stats(w); },
          "The last step's statistics as a dict (sweeps, residual, closed, bonds, ...).")
      .def_property_readonly("time", [](const PyWorld& w) { return w.world.state().time; })
      .def_property_readonly("step_count", [](const PyWorld& w) { return w.world.state().step; })
      .def_property_readonly("disc_count",
                             [](const PyWorld& w) { return w.world.model().disc_count(); })
      .def_property_readonly("dt", [](const PyWorld& w) { return w.world.model().def.solver.dt; })
      .def_property_readonly("gravity",
                             [](const PyWorld& w) {
                               const qs::Vec2 g = w.world.model().def.gravity;
                               return py::make_tuple(g.x, g.y);
                             })
      .def_property_readonly(
          "bodies",
          [](const PyWorld& w) {
            py::dict d;
            for (std::size_t k = 0; k < w.body_names.size(); ++k)
              d[py::str(w.body_names[k])] = w.body_index[k];
            return d;
          },
          "The scene's [[bodies]] by name: their disc indices.")
      .def("kinetic_energy",
           [](const PyWorld& w) { return qs::kinetic_energy(w.world.model(), w.world.state()); })
      .def("state_hash", [](const PyWorld& w) { return qs::hash_state(w.world.state()); });
}

}  // namespace

PYBIND11_MODULE(quicksand, m) {
  m.doc() =
      "quicksand: 2D non-smooth contact dynamics of cohesive granular matter (docs/python.md)";
  m.attr("__version__") = qs::io::project_version();
  init_world(m);
  m.def(
      "load_scene",
      [](const fs::path& path, const py::object& overrides) {
        return translate([&] {
          quicksand::RunSetup setup =
              quicksand::prepare_run(path, as_overrides(overrides), std::nullopt);
          PyWorld w{std::move(setup.world), {}, std::move(setup.body_index)};
          for (const qs::io::BodySpec& b : setup.scene.bodies)
            w.body_names.push_back(b.name);
          return w;
        });
      },
      py::arg("path"), py::arg("overrides") = py::none(),
      "A World from a scene file, with --set style overrides (a list of 'key=value' or a dict).");
  m.def(
      "load_sample",
      [](const fs::path& folder) {
        return translate([&] { return PyWorld{quicksand::load_sample(folder), {}, {}}; });
      },
      py::arg("folder"), "The World of a sample folder that prepare() or quicksand prepare wrote.");
  m.def("prepare", &prepare, py::arg("out"), py::arg("file") = py::none(),
        py::arg("overrides") = py::none(), py::arg("replace") = false,
        "Prepares a sample into the folder `out` (as quicksand prepare) from a preparation file "
        "or the defaults, with overrides; returns its summary.");
  m.def("penetrate", &penetrate, py::arg("sample"), py::kw_only(), py::arg("force"),
        py::arg("overrides") = py::none(), py::arg("out") = py::none(), py::arg("replace") = false,
        "Drives an intruder into the sample folder with F_d = force x F_c. Returns {'summary': "
        "dict, 'series': {column: array}, 'path': out}; with `out`, the run folder of quicksand "
        "penetrate is written too.");
  m.def("pullout", &pullout, py::arg("run"), py::kw_only(), py::arg("overrides") = py::none(),
        py::arg("out") = py::none(), py::arg("replace") = false,
        "The pull-out from the end of a penetration run folder; returns as penetrate().");
  m.def("shear", &shear, py::arg("sample"), py::kw_only(), py::arg("depths") = py::none(),
        py::arg("overrides") = py::none(), py::arg("out"), py::arg("replace") = false,
        "The shear profile of the sample into the run folder `out`; returns load_run(out).");
  m.def("load_run", &load_run, py::arg("folder"),
        "A run folder's summary and manifest (dicts) and series (columns as arrays).");
  m.def(
      "view",
      [](const fs::path& folder, const std::optional<fs::path>& out) {
        const fs::path file = out ? *out : folder / "view.html";
        translate([&] { return qs::io::write_viewer(folder, file); });
        return file;
      },
      py::arg("folder"), py::arg("out") = py::none(),
      "Writes the animated page of a run's frames (as quicksand view); returns its path.");
}
