// viaduct._core: the engine's entry points for Python (issue 22, docs/python.md), the same calls the
// command line makes, so that a result from Python is the command line's result. The package
// python/viaduct/__init__.py re-exports them and adds load() (pure Python).
//
// Inputs are a dict (converted to the JSON the strict file reader would give) or a path to a JSON file
// (read by that reader). Bad input raises viaduct.InputError (a ValueError) carrying the JSON pointer.
// The solves run without the GIL: several Python threads run several passages or campaigns at once.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "campaigns/file/campaign.hpp"
#include "campaigns/run/line.hpp"
#include "campaigns/run/runner.hpp"
#include "campaigns/run/shard.hpp"
#include "campaigns/store/store.hpp"
#include "commands.hpp"
#include "engine/build_info.hpp"
#include "input/json_file.hpp"
#include "input/json_input.hpp"
#include "model_file/model_json.hpp"
#include "engine/simulate.hpp"
#include "engine/train_model.hpp"
#include "engine/vehicle.hpp"
#include "eurocode/trains.hpp"
#include "output_files.hpp"
#include "psd/defects.hpp"
#include "psd/errors.hpp"
#include "psd/profile_spec.hpp"
#include "psd/realisation.hpp"

namespace py = pybind11;
using nlohmann::json;

namespace {

// viaduct.InputError, created at import; kept for the life of the process (the translator needs it).
PyObject* input_error_type = nullptr;

// ---- Python values ↔ JSON ----

// A Python value as the JSON a file would hold: dict (str keys), list/tuple, str, bool, int, float, None,
// numpy scalars and arrays. InputError at the value's pointer for anything else, for NaN or ±inf (a JSON
// file cannot hold them either) and for nesting deeper than the file reader allows.
json to_json(const py::handle& v, const std::string& pointer, std::size_t depth = 0) {
  if (depth > viaduct::max_json_depth)
    throw viaduct::InputError(pointer, "found nesting deeper than " + std::to_string(viaduct::max_json_depth) +
                                           " levels, expected a JSON document (a dict that contains itself?)");
  if (v.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>();
  if (py::isinstance<py::int_>(v)) {
    // As the file parser reads them: a non-negative integer is unsigned (parsers that want one, as the
    // profile SPEC's seed, accept only that), a negative one signed.
    try {
      if (v.cast<py::int_>() >= py::int_(0)) return v.cast<unsigned long long>();
      return v.cast<long long>();
    } catch (const py::cast_error&) {
      throw viaduct::InputError(pointer, "found " + py::str(v).cast<std::string>() + ", expected an integer of 64 bits");
    }
  }
  if (py::isinstance<py::float_>(v)) {
    const double x = v.cast<double>();
    if (!std::isfinite(x))
      throw viaduct::InputError(pointer, "found " + py::str(v).cast<std::string>() + ", expected a finite number");
    return x;
  }
  if (py::isinstance<py::str>(v)) {
    std::string s = v.cast<std::string>();
    viaduct::refuse_nul(s, pointer, false);  // as the file reader refuses it
    return s;
  }
  if (py::isinstance<py::dict>(v)) {
    json o = json::object();
    for (const auto& [key, value] : v.cast<py::dict>()) {
      if (!py::isinstance<py::str>(key))
        throw viaduct::InputError(pointer, "found the key " + py::repr(key).cast<std::string>() + ", expected string keys");
      const std::string k = key.cast<std::string>();
      viaduct::refuse_nul(k, viaduct::json_pointer_append(pointer, k), true);
      o[k] = to_json(value, viaduct::json_pointer_append(pointer, k), depth + 1);
    }
    return o;
  }
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    json a = json::array();
    std::size_t i = 0;
    for (const auto& item : v) a.push_back(to_json(item, viaduct::json_pointer_append(pointer, i++), depth + 1));
    return a;
  }
  // numpy: arrays as lists, scalars (np.int64, np.bool_, …) as their Python value.
  if (py::hasattr(v, "dtype") && py::hasattr(v, "tolist")) return to_json(v.attr("tolist")(), pointer, depth);
  throw viaduct::InputError(pointer, "found a Python " + py::str(v.get_type().attr("__name__")).cast<std::string>() +
                                         ", expected a JSON value (dict, list, str, number, bool or None)");
}

py::object to_python(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return py::none();
    case json::value_t::boolean: return py::bool_(j.get<bool>());
    case json::value_t::number_integer: return py::int_(j.get<long long>());
    case json::value_t::number_unsigned: return py::int_(j.get<unsigned long long>());
    case json::value_t::number_float: return py::float_(j.get<double>());
    case json::value_t::string: return py::str(j.get_ref<const std::string&>());
    case json::value_t::array: {
      py::list l;
      for (const auto& e : j) l.append(to_python(e));
      return l;
    }
    case json::value_t::object: {
      py::dict d;
      for (const auto& [k, e] : j.items()) d[py::str(k)] = to_python(e);
      return d;
    }
    default: return py::none();  // binary and discarded values never occur in our JSON
  }
}

// An input given as a dict, or as a path (str or os.PathLike) to a JSON file. base_dir: what relative
// file names inside it refer to — the file's folder, or the working folder for a dict (as a file there).
struct JsonInput {
  json root;
  std::string base_dir;
};

bool is_path(const py::handle& v) { return py::isinstance<py::str>(v) || py::hasattr(v, "__fspath__"); }

JsonInput read_input(const py::object& v) {
  if (is_path(v)) {
    const std::string path = py::module_::import("os").attr("fspath")(v).cast<std::string>();
    py::gil_scoped_release unlocked;  // a large file is read and parsed without holding up other threads
    return {viaduct::read_json_file(path), std::filesystem::path(path).parent_path().string()};
  }
  return {to_json(v, ""), ""};
}

// ---- Errors: viaduct.InputError(ValueError) with .pointer ----

// Sets viaduct.InputError(message) with .pointer as the pending Python error.
void set_input_error(const std::string& pointer, const std::string& message) {
  try {
    py::object error = py::reinterpret_borrow<py::object>(input_error_type)(py::str(message));
    error.attr("pointer") = py::str(pointer);
    PyErr_SetObject(input_error_type, error.ptr());
  } catch (py::error_already_set& e) {
    e.restore();  // creating the error failed: that error is raised instead
  }
}

void translate_input_errors(std::exception_ptr p) {
  if (!p) return;
  try {
    std::rethrow_exception(p);
  } catch (const viaduct::InputError& e) {
    // The command line's wording: "input error at <pointer>: <what was found and expected>".
    // The message as the command line prints it (printable: a key "\u0000" cut what() short).
    const std::string pointer = e.pointer().empty() ? "/" : e.pointer();
    set_input_error(pointer, "input error at " + e.printed_pointer() + ": " + e.message());
  } catch (const viaduct::psd::InvalidInput& e) {
    set_input_error("/" + e.field, std::string("input error at /") + e.what());
  } catch (const viaduct::FieldError& e) {
    const std::string pointer = e.input_error("").pointer();  // as apps/run_guarded.cpp reports it
    set_input_error(pointer, "input error at " + pointer + ": " + e.message());
  } catch (const std::invalid_argument& e) {
    // The vehicle model's messages name a vehicle (mapped as apps/run_guarded.cpp maps it).
    const std::string pointer = viaduct::cli::pointer_of_builder_message(e.what());
    set_input_error(pointer.empty() ? "/" : pointer,
                    pointer.empty() ? std::string("input error: ") + e.what() : "input error at " + pointer + ": " + e.what());
  }
}

// ---- simulate ----

// One passage: summary.json's dict and history.csv's columns. The columns are views into the engine's
// own row-major history (no copy), kept alive by the arrays that look into it.
struct Passage {
  py::dict summary;
  py::dict history;
};

py::array column_view(const std::shared_ptr<viaduct::History>& h, std::size_t c, const py::object& owner) {
  const std::size_t nc = h->columns.size();
  return py::array_t<double>({static_cast<py::ssize_t>(h->n_rows())}, {static_cast<py::ssize_t>(nc * sizeof(double))},
                             h->values.data() + c, owner);
}

Passage simulate(const py::object& model, bool history) {
  const JsonInput in = read_input(model);
  json summary;
  auto h = std::make_shared<viaduct::History>();
  {
    py::gil_scoped_release unlocked;
    // What `viaduct simulate MODEL.json -o DIR` runs (apps/cmd_simulate.cpp), and the summary.json it writes.
    const viaduct::PassageInput input = viaduct::parse_model(in.root, in.base_dir);
    const viaduct::StructureModel structure = viaduct::StructureModel::build(input.bridge, input.track);
    viaduct::PassageResult result = viaduct::simulate_passage(structure, input, history);
    summary = viaduct::cli::passage_summary_json(structure, result);
    summary["provenance"] = viaduct::run_provenance(1, 1);  // a passage runs on one thread
    *h = std::move(result.history);
  }
  Passage p;
  p.summary = to_python(summary).cast<py::dict>();
  auto* keep = new std::shared_ptr<viaduct::History>(h);
  const py::capsule owner(keep, [](void* q) { delete static_cast<std::shared_ptr<viaduct::History>*>(q); });
  for (std::size_t c = 0; c < h->columns.size(); ++c) p.history[py::str(h->columns[c])] = column_view(h, c, owner);
  return p;
}

// ---- modes ----

py::object modes(const py::object& model, int n, std::optional<double> train_at_m, std::optional<std::vector<double>> sweep_m,
                 bool shapes) {
  viaduct::cli::ModesRequest request;
  if (n < 1 || n > viaduct::cli::max_modes)
    throw py::value_error("n: found " + std::to_string(n) + ", expected 1 to " + std::to_string(viaduct::cli::max_modes));
  request.n_modes = n;
  if (train_at_m) request.train_at_m = *train_at_m;
  if (sweep_m) {
    if (sweep_m->size() != 3) throw py::value_error("sweep_m: expected (from_m, to_m, step_m)");
    request.sweep_m = *sweep_m;
  }
  request.shapes = shapes;
  const JsonInput in = read_input(model);
  json out;
  {
    py::gil_scoped_release unlocked;
    out = viaduct::cli::modes_json(in.root, in.base_dir, request);  // what `viaduct modes` prints
  }
  return to_python(out);
}

// ---- trains ----

std::vector<std::string> train_names() {
  std::vector<std::string> names;
  std::set<std::string> seen;
  for (const auto& t : viaduct::eurocode::train_library())
    if (seen.insert(t.name).second) names.push_back(t.name);
  for (const auto& name : viaduct::train_preset_names())  // multibody only (ICE2 is both)
    if (seen.insert(name).second) names.push_back(name);
  return names;
}

// ---- profile ----

py::tuple profile(const py::object& spec, bool derivatives) {
  // As `viaduct profile SPEC.json -o profile.csv` (apps/cmd_profile.cpp): parse, plan, realise, defects.
  const JsonInput in = read_input(spec);
  viaduct::psd::Profile p;
  {
    py::gil_scoped_release unlocked;
    viaduct::psd::ProfileSpec s = viaduct::psd::parse_profile_spec(in.root);
    s.options.derivatives = derivatives;
    try {
      const viaduct::psd::SynthesisPlan plan = viaduct::psd::make_plan(s.options);
      p = viaduct::psd::realise(plan, s.seed, s.realisation);
      viaduct::psd::add_defects(s.defects, p);
    } catch (const viaduct::psd::InvalidInput& e) {
      viaduct::psd::rethrow_spec_error(e, in.root, s);
    }
  }
  const std::size_t n = p.z_m.size();
  py::array_t<double> x(static_cast<py::ssize_t>(n));
  auto xs = x.mutable_unchecked<1>();
  for (std::size_t i = 0; i < n; ++i) xs(static_cast<py::ssize_t>(i)) = static_cast<double>(i) * p.dx_m;  // as the CSV's x_m
  py::array_t<double> z(static_cast<py::ssize_t>(n), p.z_m.data());
  if (!derivatives) return py::make_tuple(x, z);
  return py::make_tuple(x, z, py::array_t<double>(static_cast<py::ssize_t>(n), p.dz_dx.data()),
                        py::array_t<double>(static_cast<py::ssize_t>(n), p.d2z_dx2_per_m.data()));
}

// ---- run ----

std::mutex& run_mutex() {
  static std::mutex m;
  return m;
}

// The SIGINT and SIGTERM handlers as they were (Python's), put back whatever happens: run_campaign_cli
// installs its own for the case loop.
struct KeepSignalHandlers {
  struct sigaction int_handler {
  }, term_handler{};
  KeepSignalHandlers() {
    sigaction(SIGINT, nullptr, &int_handler);
    sigaction(SIGTERM, nullptr, &term_handler);
  }
  ~KeepSignalHandlers() {
    sigaction(SIGINT, &int_handler, nullptr);
    sigaction(SIGTERM, &term_handler, nullptr);
  }
  KeepSignalHandlers(const KeepSignalHandlers&) = delete;
  KeepSignalHandlers& operator=(const KeepSignalHandlers&) = delete;
};

int run(const py::object& campaign, const std::string& out, std::optional<int> threads, bool resume, bool repair, bool force,
        bool quiet, const py::object& progress) {
  namespace vc = viaduct::campaigns;
  const JsonInput in = read_input(campaign);
  vc::RunOptions opt;
  opt.output_dir = out;
  opt.base_dir = in.base_dir;
  if (threads) {
    if (*threads < 1 || *threads > viaduct::cli::max_threads_option())
      throw py::value_error("threads: found " + std::to_string(*threads) + ", expected 1 to " +
                            std::to_string(viaduct::cli::max_threads_option()) + " (at most 4 per core of this machine)");
    opt.threads = *threads;
  }
  opt.resume = resume;
  opt.repair = repair;
  opt.force = force;
  opt.quiet = quiet;
  // progress(finished, to_run) after each case of this run, called (with the GIL) where the runner ticks
  // its progress bar. An exception in it stops the run as Ctrl-C would, and is raised once the run has
  // stopped.
  std::optional<py::error_already_set> progress_error;
  if (!progress.is_none())
    opt.on_case_stored = [&](std::size_t finished, std::size_t to_run) {
      py::gil_scoped_acquire locked;
      if (progress_error) return;
      try {
        progress(finished, to_run);
      } catch (py::error_already_set& e) {
        progress_error.emplace(std::move(e));
        vc::stop_requested().store(true);
      }
    };
  int status = 0;
  bool stopped = false;
  {
    py::gil_scoped_release unlocked;
    // One campaign run at a time in a process: the stop flag and the SIGINT/SIGTERM handlers are the
    // process's (campaigns/cases/cases.hpp stop_requested), so a second run() waits, the GIL released, for the
    // first (a campaign keeps every core busy anyway; simulate() calls do run side by side).
    const std::lock_guard<std::mutex> one_run_at_a_time(run_mutex());
    const KeepSignalHandlers python_handlers;
    // A campaign that does not parse raises (with its pointer) rather than print and return 2; what only
    // the run can tell (a foreign store, too many cases) is the command line's status 2 and message.
    // A line (docs/campaign.md, "A whole line"): its table read here (a bad row raises at its row and column),
    // each bridge's campaign then validated by the run, as `viaduct run LINE.json -o OUT --no-report`.
    const bool line = vc::is_line_campaign(in.root);
    if (line) (void)vc::line_bridges(in.root, in.base_dir);
    else (void)vc::parse_campaign(in.root, in.base_dir);
    // `viaduct run CAMPAIGN.json -o OUT --no-report` (apps/cmd_run.cpp) on one process. SIGINT stops it
    // as it stops the command: no new case starts, the finished ones are kept, status 3.
    status = line ? vc::run_line_cli(in.root, opt, nullptr) : vc::run_whole_campaign_cli(in.root, opt);
    stopped = vc::stop_requested().exchange(false);
  }
  if (progress_error) throw std::move(*progress_error);
  // Ctrl-C stopped the case loop (status 3, the finished cases kept); one that came while a complete
  // run wrote its exports changed nothing, and the status and summary stand.
  if (stopped && status == 3) {
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  }
  return status;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "Viaduct's C++ engine (docs/python.md); use it through the package `viaduct`.";

  static py::exception<viaduct::InputError> input_error(m, "InputError", PyExc_ValueError);
  input_error.attr("__doc__") =
      "Bad input (a ValueError): .pointer is the RFC 6901 JSON pointer of the offending value in the model, "
      "campaign or SPEC (\"/bridge/spans_m/0\"); str(e) is the command line's message.";
  input_error.attr("pointer") = py::str("");
  input_error_type = input_error.ptr();
  Py_INCREF(input_error_type);  // held for the translator as long as the process lives
  py::register_local_exception_translator(translate_input_errors);

  py::class_<Passage>(m, "Passage", "One passage: .summary (summary.json as a dict), .history (history.csv's columns).")
      .def_readonly("summary", &Passage::summary, "summary.json of `viaduct simulate` as a dict")
      .def_readonly("history", &Passage::history,
                    "history.csv's columns: name -> 1-D numpy array (SI units, views of the engine's history)")
      .def("__repr__", [](const Passage& p) {
        const auto& s = p.summary;
        return "<viaduct.Passage " + py::str(s.contains("analysis") ? s["analysis"] : py::str("?")).cast<std::string>() + ", " +
               std::to_string(p.history.size()) + " history columns>";
      });

  m.def("simulate", &simulate, py::arg("model"), py::arg("history") = true,
        "simulate(model, history=True) -> Passage\n\n"
        "One passage of MODEL.json (docs/model-format.md), as `viaduct simulate MODEL.json -o DIR`.\n"
        "model: a dict, or the path of a MODEL.json (relative file names in it are read from its folder;\n"
        "in a dict, from the working folder). Returns .summary (the dict of DIR/summary.json) and .history\n"
        "(column name -> numpy array, the columns of DIR/history.csv; empty with history=False).\n"
        "Releases the GIL while it solves. Raises InputError (with .pointer) for bad input.");
  m.def("modes", &modes, py::arg("model"), py::arg("n") = 6, py::arg("train_at_m") = py::none(), py::arg("sweep_m") = py::none(),
        py::arg("shapes") = false,
        "modes(model, n=6, train_at_m=None, sweep_m=None, shapes=False) -> dict\n\n"
        "Natural frequencies of a MODEL.json's structure, as `viaduct modes MODEL.json -n N [--train-at-m X]\n"
        "[--sweep-m FROM,TO,STEP] [--shapes]` prints them (the same dict): frequencies_hz and bridge_mass_fraction\n"
        "of track + bridge, bridge_alone_frequencies_hz and modal_groups_frequencies_hz with a track, the Rayleigh\n"
        "fit (a deck with torsion: modal_groups_mode_kinds labels each modal-group mode bending or torsional,\n"
        "modal_groups_tracks lists them per loaded track up to the EN cut-off); train_at_m parks the model's\n"
        "train (leading wheel at x, m), sweep_m=(from_m, to_m, step_m) sweeps it along the bridge (bridge\n"
        "frequency against Fryba's concentrated-mass estimate); shapes adds the deck's mode shapes.\n"
        "Raises InputError (with .pointer) for bad input.");
  m.def("trains", &train_names,
        "trains() -> list of str\n\n"
        "The built-in train names of `viaduct trains`: the axle-list library (HSLM-A1 ... A10 of EN 1991-2\n"
        "and the real trains with a public axle list, eurocode/trains.hpp), then the trains that exist only\n"
        "as multibody models (engine/vehicle_presets.cpp), each name once.");
  m.def("profile", &profile, py::arg("spec"), py::arg("derivatives") = false,
        "profile(spec, derivatives=False) -> (x_m, z_m) or (x_m, z_m, dz_dx, d2z_dx2_per_m)\n\n"
        "A track-irregularity realisation from a profile SPEC (docs/psd.md), a dict or a path, as\n"
        "`viaduct profile SPEC.json -o profile.csv [--derivatives]`: numpy arrays in metres (x from 0 at dx_m).\n"
        "Raises InputError (with .pointer) for a bad SPEC.");
  m.def("run", &run, py::arg("campaign"), py::arg("out"), py::arg("threads") = py::none(), py::arg("resume") = false,
        py::arg("repair") = false, py::arg("force") = false, py::arg("quiet") = true, py::arg("progress") = py::none(),
        "run(campaign, out, threads=None, resume=False, repair=False, force=False, quiet=True, progress=None) -> int\n\n"
        "The exit status of `viaduct run CAMPAIGN.json -o OUT --no-report`: 0 all checks pass, 1 a check fails\n"
        "or is unresolved,\n"
        "2 refused (a foreign store, too many cases without force, ...; the message is on stderr), 3 the run\n"
        "failed. Use viaduct.run, which also returns OUT/summary.json.");
  m.def(
      "store_damage", [](const std::string& path) { return viaduct::campaigns::store_damage(path); }, py::arg("path"),
      "store_damage(path) -> str\n\n"
      "What is damaged in the results.sqlite at path, as `viaduct run --resume` and `viaduct report` check it:\n"
      "SQLite's structure, every case row's and tidy row's checksum, the metrics table against the case records\n"
      "(the table and the row named); \"\" for a sound store. Used by viaduct.load().");
}
