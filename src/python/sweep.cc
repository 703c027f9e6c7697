// hummingbird.sweep: a whole sweep (the library's run_sweep) from a sweep file or a dict, on its own
// thread while this one watches for Ctrl-C; results.csv's columns come back as numpy arrays (a
// DataFrame when pandas is installed). Python controllers are refused: a sweep flies plugins on
// threads of its own (docs/python.md says how to sweep a Python controller by hand).
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "bindings.h"
#include "host/home.h"
#include "sweep/results.h"

namespace hummingbird::python {
namespace {

// A dict as a sweep file (JSON is YAML) in a folder of its own; a relative scene is taken from the
// working folder, else among the shipped scenes.
std::string sweep_file_of(const py::dict& d, std::string* folder) {
  nlohmann::json j = to_json(d);
  if (j.contains("scene") && j["scene"].is_string()) {
    std::string scene = j["scene"];
    if (!scene.empty() && scene[0] != '/')
      j["scene"] = std::filesystem::absolute(api::shipped(scene)).lexically_normal().string();
  }
  char tmpl[] = "/tmp/hummingbird_sweep_XXXXXX";
  if (!::mkdtemp(tmpl)) throw OutputError("cannot create a folder for the sweep dict in /tmp");
  *folder = tmpl;
  const std::string path = *folder + "/" + (j.contains("name") && j["name"].is_string() ? std::string(j["name"]) : "sweep") + ".yaml";
  std::ofstream(path) << j.dump(2) << "\n";
  return path;
}

// One column of results.csv: the counts (index, integrator_steps) as integers, other numbers as
// float64 (an axis of whole degrees too), anything else as text.
py::object column(const std::string& name, const std::vector<std::string>& cells) {
  bool ints = true, numbers = true;
  for (const std::string& c : cells) {
    char* end = nullptr;
    std::strtod(c.c_str(), &end);
    if (c.empty() || *end) numbers = ints = false;
    if (c.find_first_not_of("-0123456789") != std::string::npos) ints = false;
  }
  ints = ints && (name == "index" || name == "integrator_steps");
  const py::module_ numpy = py::module_::import("numpy");
  py::list values;
  for (const std::string& c : cells) {
    if (ints) values.append(std::stoll(c));
    else if (numbers) values.append(std::strtod(c.c_str(), nullptr));
    else values.append(c);
  }
  return numpy.attr("array")(values, py::arg("dtype") = ints ? "int64" : numbers ? "float64" : "str");
}

py::dict read_results(const std::string& csv) {
  std::ifstream in(csv);
  if (!in) throw OutputError("cannot read '" + csv + "'");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream header(line);
  for (std::string name; std::getline(header, name, ',');) names.push_back(name);
  std::vector<std::vector<std::string>> cells(names.size());
  while (std::getline(in, line)) {
    std::stringstream row(line);
    size_t k = 0;
    for (std::string cell; k < names.size() && std::getline(row, cell, ',');) cells[k++].push_back(cell);
    for (; k < names.size(); ++k) cells[k].push_back("");
  }
  py::dict d;
  for (size_t k = 0; k < names.size(); ++k) d[py::str(names[k])] = column(names[k], cells[k]);
  return d;
}

py::object sweep(const py::object& sweep_in, int jobs, bool progress, const std::optional<std::string>& out,
                 bool resume, const std::string& keep, bool force, const py::object& controller) {
  if (!controller.is_none())
    throw py::value_error("sweep(controller=...): a sweep flies controller plugins on threads of its own, so a "
                          "Python controller cannot be swept; loop over hummingbird.fly(scene.copy() with set(...)) "
                          "instead (one flight at a time), or build the controller as a plugin "
                          "(docs/controllers.md, \"Writing a controller\")");
  SweepRequest request;
  std::string temp;
  request.sweep = py::isinstance<py::dict>(sweep_in)
                      ? sweep_file_of(sweep_in.cast<py::dict>(), &temp)
                      : api::shipped(py::module_::import("os").attr("fspath")(sweep_in).cast<std::string>());
  request.jobs = jobs;
  if (out) request.out = *out;
  request.resume = resume;
  request.keep = keep;
  request.force = force;
  std::atomic<bool> stop{false};
  SweepCallbacks callbacks;
  callbacks.stop = &stop;
  if (progress)
    callbacks.progress = [](long done, long total) {
      std::fprintf(stderr, "\rhummingbird sweep: %ld/%ld flights%s", done, total, done == total ? "\n" : "");
    };
  callbacks.warning = [](const std::string& w) { std::fprintf(stderr, "hummingbird sweep: warning: %s\n", w.c_str()); };
  if (progress) callbacks.note = [](const std::string& n) { std::fprintf(stderr, "hummingbird sweep: %s\n", n.c_str()); };
  SweepReport report;
  try {
    run_interruptible([&] { report = api::sweep(request, callbacks); }, [&] { stop = true; });
  } catch (...) {
    if (!temp.empty()) std::filesystem::remove_all(temp);
    throw;
  }
  if (!temp.empty()) std::filesystem::remove_all(temp);
  if (report.must_end_process)
    throw std::runtime_error("a controller call of the sweep is stuck and its thread cannot be given back: end this "
                             "process (" + report.message + ")");
  if (!report.written) throw std::runtime_error("the sweep wrote no results: " + report.status + " " + report.message);
  py::dict columns = read_results(report.shown + "/results.csv");
  try {
    return py::module_::import("pandas").attr("DataFrame")(columns);
  } catch (py::error_already_set& e) {
    if (!e.matches(PyExc_ImportError)) throw;
  }
  return std::move(columns);
}

}  // namespace

void bind_sweep(py::module_& m) {
  m.def(
      "sweep", &sweep, py::arg("sweep"), py::kw_only(), py::arg("jobs") = 0, py::arg("progress") = true,
      py::arg("out") = py::none(), py::arg("resume") = false, py::arg("keep") = "failures",
      py::arg("force") = false, py::arg("controller") = py::none(),
      "Runs a sweep: sweep is a sweep file's path (shipped ones found as load_scene finds scenes) or a dict "
      "of the same keys (name, scene, vary, success, ...). jobs: threads of flights (0: one per core it may "
      "use). out: the output folder (default output/<name>, as `hummingbird sweep`). Writes results.csv, "
      "sweep.json and the maps there, and returns results.csv's columns as a dict of numpy arrays (a pandas "
      "DataFrame when pandas is installed). progress: a progress line on stderr. Ctrl-C stops it, keeping "
      "every finished flight (resume=True flies the rest), and raises KeyboardInterrupt. A Python "
      "controller cannot be swept (ValueError): loop over fly() instead.");
}

}  // namespace hummingbird::python
