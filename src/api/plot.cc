// api::plot (hummingbird/plot.h): each folder recognised as a run's or a sweep's by the files those
// commands leave, read back (a run's with read_flight, a sweep's sweep.json and results.csv checked
// against each other as --resume checks them), the pictures drawn by figures/ into the output folder's
// staging and put in place with plot.json.
#include "hummingbird/plot.h"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "figures/gnuplot.h"
#include "figures/overlay_plots.h"
#include "figures/sweep_plots.h"
#include "hummingbird/api.h"
#include "output/output_folder.h"
#include "sweep/results.h"

namespace hummingbird::api {
namespace {
namespace fs = std::filesystem;

constexpr size_t kMaxFolders = 16;
const std::string kRunFolder = "a run's folder (state.csv and summary.json, as `hummingbird run` writes it)";
const std::string kSweepFolder = "a sweep's folder (sweep.json and results.csv, as `hummingbird sweep` writes it)";

bool is_run(const std::string& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw InputError(folder, "", 0, 0, fs::exists(folder, ec) ? "expected a folder, got a file" : "no such folder");
  const bool summary = fs::exists(fs::path(folder) / "summary.json", ec);
  const bool sweep = fs::exists(fs::path(folder) / "sweep.json", ec);
  if (summary != sweep) return summary;
  const std::string expected = "expected " + kRunFolder + " or " + kSweepFolder;
  for (const auto& [file, what] : {std::pair{"compare.json", "a comparison's folder"}, std::pair{"plot.json", "a plot's folder"}})
    if (fs::exists(fs::path(folder) / file, ec)) throw InputError(folder, "", 0, 0, std::string("is ") + what + "; " + expected);
  throw InputError(folder, "", 0, 0, "not a folder Hummingbird wrote: " + expected);
}

// The legend's names: the labels given, else the folders' names (their paths when two are the same).
std::vector<std::string> labels_of(const PlotRequest& r) {
  if (!r.labels.empty()) {
    if (r.labels.size() != r.folders.size())
      throw InputError("--labels", "", 0, 0,
                       std::to_string(r.labels.size()) + (r.labels.size() == 1 ? " label for " : " labels for ") +
                           std::to_string(r.folders.size()) + (r.folders.size() == 1 ? " folder" : " folders") +
                           "; expected one label per folder, in the folders' order");
    for (size_t k = 0; k < r.labels.size(); ++k)
      if (r.labels[k].empty())
        throw InputError("--labels", "", 0, 0, "label " + std::to_string(k + 1) + " is empty; expected a name per folder");
    return r.labels;
  }
  std::vector<std::string> names;
  for (const std::string& f : r.folders) {
    fs::path p = fs::path(f).lexically_normal();
    if (!p.has_filename()) p = p.parent_path();
    if (p.filename().empty() || p.filename() == "." || p.filename() == "..") p = fs::absolute(p).lexically_normal();
    names.push_back(p.filename().string());
  }
  if (std::set<std::string>(names.begin(), names.end()).size() != names.size()) return r.folders;
  return names;
}

OverlayFlight overlay_flight(const std::string& folder, const std::string& label) {
  const FlightFiles f = read_flight(folder);
  if (f.t.size() == 0) throw InputError((fs::path(folder) / "state.csv").string(), "", 0, 0, "no samples to draw");
  OverlayFlight o{label, f.t, f.x, f.u, f.sigma, {}, 0};
  const auto& names = f.extra_columns;
  for (size_t k = 0; k + 2 < names.size(); ++k)
    if (names[k] == "o_des1" && names[k + 1] == "o_des2" && names[k + 2] == "o_des3")
      o.o_des = f.extra.middleCols(static_cast<Eigen::Index>(k), 3);
  const nlohmann::json& v = f.summary.value("vehicle", nlohmann::json::object());
  if (v.is_object() && v.contains("sigma_max") && v["sigma_max"].is_number()) o.sigma_max = v["sigma_max"].get<double>();
  return o;
}

std::string text_of(const fs::path& file, const std::string& what) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "", 0, 0, (fs::exists(file) ? "cannot be read; expected " : "no such file; expected ") + what);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// One axis of sweep.json's "vary".
SweepAxis axis_of(const nlohmann::json& a) {
  SweepAxis ax;
  ax.key = a.at("key").get<std::string>();
  if (a.contains("grid")) {
    ax.a = a["grid"].at("from").get<double>();
    ax.b = a["grid"].at("to").get<double>();
    ax.count = a["grid"].at("count").get<long>();
  } else if (a.contains("uniform")) {
    ax.kind = SweepAxis::Kind::kUniform;
    ax.a = a["uniform"].at(0).get<double>();
    ax.b = a["uniform"].at(1).get<double>();
  } else {
    ax.kind = SweepAxis::Kind::kNormal;
    ax.a = a.at("normal").at("mean").get<double>();
    ax.b = a["normal"].at("std").get<double>();
  }
  return ax;
}

// A sweep's folder: the sweep as its sweep.json resolved it, checked against results.csv's header.
SweepFolder sweep_folder(const std::string& folder, const std::string& label) {
  const fs::path json_file = fs::path(folder) / "sweep.json";
  const nlohmann::json j = nlohmann::json::parse(text_of(json_file, kSweepFolder), nullptr, false);
  SweepFolder f;
  f.label = label;
  try {
    if (j.is_discarded() || !j.contains("provenance")) throw std::invalid_argument("no provenance");
    const nlohmann::json& s = j.at("sweep");
    f.sweep.name = s.at("name").get<std::string>();
    for (const auto& a : s.at("vary")) f.sweep.axes.push_back(axis_of(a));
    for (const auto& c : s.at("controllers")) f.controllers.push_back(c.at("name").get<std::string>());
    f.sweep.random = s.contains("samples");
    if (f.sweep.random) f.sweep.samples = s["samples"].get<long>();
    if (f.sweep.axes.empty() || f.controllers.empty()) throw std::invalid_argument("no axes");
  } catch (const std::exception&) {
    throw InputError(json_file.string(), "", 0, 0, "not a Hummingbird sweep.json; expected " + kSweepFolder);
  }
  const fs::path csv = fs::path(folder) / "results.csv";
  f.results = text_of(csv, kSweepFolder);
  const std::string first = f.results.substr(0, f.results.find('\n'));
  f.sweep.tracks = first.find(",tracking_rms,") != std::string::npos;
  const std::string header = results_header(f.sweep);
  if (first + "\n" != header)
    throw InputError(csv.string(), "", 1, 0,
                     "expected the header " + header.substr(0, header.size() - 1) + " (the sweep its sweep.json records)");
  return f;
}

// Why these sweeps cannot share a picture, or "".
std::string sweeps_problem(const std::vector<SweepFolder>& s, const std::vector<std::string>& folders) {
  for (size_t k = 0; k < s.size(); ++k) {
    const size_t n = s[k].sweep.axes.size();
    if (n > 2 || (n == 2 && s[k].sweep.random))
      return folders[k] + ": " + (s[k].sweep.random ? "random samples of " : "a grid of ") + std::to_string(n) +
             " axes; plot draws sweeps of one axis or 2-axis grids (its own plots/ has its pictures)";
    if (n != s[0].sweep.axes.size())
      return folders[0] + " varies " + std::to_string(s[0].sweep.axes.size()) + " keys and " + folders[k] + " " +
             std::to_string(n) + "; expected sweeps of one axis, or 2-axis grids, not both";
    if (n == 1 && s[k].sweep.axes[0].key != s[0].sweep.axes[0].key)
      return folders[0] + " varies " + s[0].sweep.axes[0].key + " and " + folders[k] + " " + s[k].sweep.axes[0].key +
             "; expected one-axis sweeps of the same key (their curves share the x axis)";
    if (s[k].sweep.tracks != s[0].sweep.tracks)
      return folders[0] + " judges " + (s[0].sweep.tracks ? "tracking RMS" : "settle time") + " and " + folders[k] + " " +
             (s[k].sweep.tracks ? "tracking RMS" : "settle time") + "; expected one measure for the shared scale";
  }
  return "";
}

// gnuplot into the folder's staging, drawing plot.gp (written there first); the pictures written.
// gnuplot is fed `load 'plot.gp'`, not the script: it reads its standard input one byte per read(),
// 700,000 system calls for two flights' inline numbers (0.6 s of system time), and a file it loads
// buffered. One script (plot.gp draws them all again), so one gnuplot.
PlotReport draw(OutputFolder& out, const std::vector<std::string>& files) {
  PlotReport report;
  const PlotResult r = run_gnuplots(out.staging(), {{"load 'plot.gp'\n", files}}, "plots", 1);
  report.error = out.display(r.error);
  for (const std::string& w : r.warnings) report.warnings.push_back(out.display(w));
  report.stop_signal = r.stop_signal;
  std::error_code ec;
  for (const std::string& f : files)
    if (fs::exists(fs::path(out.staging()) / f, ec)) report.files.push_back(f);
  return report;
}

// plot.json: what was drawn, from which folders, under which labels.
void write_record(OutputFolder& out, const PlotRequest& request, const std::vector<std::string>& labels,
                  const PlotReport& report) {
  nlohmann::json j;
  j["version"] = version();
  j["kind"] = report.kind;
  j["folders"] = nlohmann::json::array();
  for (size_t k = 0; k < request.folders.size(); ++k)
    j["folders"].push_back({{"path", fs::absolute(request.folders[k]).lexically_normal().string()}, {"label", labels[k]}});
  j["plots"] = report.files;
  j["script"] = "plot.gp";
  j["warnings"] = report.warnings;
  ReservedFile(out.staging(), "plot.json").write(j);
}

// plot.gp: the script that drew plots/, the data in it, to edit and run again in the folder.
void write_script(OutputFolder& out, const std::string& script) {
  const std::string text =
      "# The gnuplot script `hummingbird plot` drew plots/ with (the flights' or sweeps' numbers inline):\n"
      "# edit it and run `gnuplot plot.gp` in this folder to draw them again.\n" + script;
  ReservedFile(out.staging(), "plot.gp", text.size()).write(text);
}

// The folders, checked: one or more, at most kMaxFolders.
void check_folder_count(const PlotRequest& request) {
  if (request.folders.empty()) throw InputError("", "", 0, 0, "expected one or more folders");
  if (request.folders.size() > kMaxFolders)
    throw InputError("", "", 0, 0, "at most " + std::to_string(kMaxFolders) + " folders");
}

// Whether the folders are runs (else sweeps); all must be of one kind.
bool folders_of_one_kind(const PlotRequest& request) {
  const bool runs = is_run(request.folders[0]);
  for (const std::string& f : request.folders)
    if (is_run(f) != runs)
      throw InputError(f, "", 0, 0, std::string("is ") + (runs ? "a sweep's" : "a run's") + " folder and " +
                                        request.folders[0] + " " + (runs ? "a run's" : "a sweep's") +
                                        "; expected folders of one kind (runs overlaid, or sweeps)");
  return runs;
}

// What plot draws: the script (plot.gp's body), the pictures it writes, and the warnings of reading
// the folders (a sweep not completed).
struct Figure {
  std::string script;
  std::vector<std::string> files, warnings;
};

Figure overlaid_runs(const PlotRequest& request, const std::vector<std::string>& labels) {
  std::vector<OverlayFlight> flights;
  for (size_t k = 0; k < request.folders.size(); ++k)
    flights.push_back(overlay_flight(request.folders[k], labels[k]));
  return {overlay_script(flights), overlay_plot_files(), {}};
}

Figure overlaid_sweeps(const PlotRequest& request, const std::vector<std::string>& labels) {
  Figure f;
  std::vector<SweepFolder> sweeps;
  for (size_t k = 0; k < request.folders.size(); ++k) {
    sweeps.push_back(sweep_folder(request.folders[k], labels[k]));
    const nlohmann::json j =
        nlohmann::json::parse(text_of(fs::path(request.folders[k]) / "sweep.json", kSweepFolder));
    if (j.value("status", "") != "completed")
      f.warnings.push_back(request.folders[k] + ": the sweep is " + j.value("status", "unfinished") +
                           "; its picture shows the flights done");
  }
  const std::string problem = sweeps_problem(sweeps, request.folders);
  if (!problem.empty()) throw InputError("", "", 0, 0, problem);
  f.script = sweep_overlay_script(sweeps);
  f.files = sweep_overlay_files(sweeps);
  return f;
}

// plot.gp, then the pictures, into the folder's staging. The pictures are all a plot makes: short of
// any (gnuplot failed or was killed midway, each missing one named in the warnings) it failed, and the
// folder keeps the previous, whole plot.
PlotReport staged(OutputFolder& out, const Figure& figure) {
  PlotReport report;
  try {
    write_script(out, figure.script);
  } catch (const OutputError& e) {
    report.error = out.display(e.what());
  }
  if (report.error.empty()) report = draw(out, figure.files);
  if (!report.stop_signal && report.error.empty() && !report.files.empty() &&
      report.files.size() < figure.files.size())
    report.error = "gnuplot drew " + std::to_string(report.files.size()) + " of the " +
                   std::to_string(figure.files.size()) + " pictures";
  return report;
}

}  // namespace

PlotReport plot(const PlotRequest& request) {
  check_folder_count(request);
  const std::vector<std::string> labels = labels_of(request);
  const bool runs = folders_of_one_kind(request);
  const Figure figure = runs ? overlaid_runs(request, labels) : overlaid_sweeps(request, labels);
  const std::string target = request.out.empty() ? "output/plot" : request.out;
  OutputFolder out(target, "plot", request.force, {"plots/", "plot.json", "plot.gp"},
                   figure.files.size() + 8);
  PlotReport report = staged(out, figure);
  report.out = target;
  report.kind = runs ? "flights" : "sweeps";
  report.warnings.insert(report.warnings.begin(), figure.warnings.begin(), figure.warnings.end());
  if (report.stop_signal || !report.error.empty() || report.files.empty()) return report;  // Nothing put in place.
  try {
    write_record(out, request, labels, report);
    for (const std::string& w : out.commit()) report.warnings.push_back(w);
  } catch (const OutputError& e) {
    report.error = out.display(e.what());
  }
  return report;
}

}  // namespace hummingbird::api
