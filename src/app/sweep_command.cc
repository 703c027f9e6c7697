// `hummingbird sweep`: reads the sweep file (src/sweep), loads each controller plugin once, checks
// everything that can be bad input before the first flight (exit 2 leaves no result), flies the
// flights on a thread pool (src/sweep/runner.h) and writes results.csv (one row per flight in index
// order, full precision, no wall times: byte-identical for any --jobs), sweep.json and flights/<i>/
// into an OutputFolder, as `run` does. A stop request keeps every finished flight; --resume flies
// only the missing ones.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "app/commands.h"
#include "app/output_folder.h"
#include "app/outputs.h"
#include "app/prepare.h"
#include "app/sweep_plots.h"
#include "flight/stop.h"
#include "sweep/runner.h"
#include "sweep/sweep.h"

namespace hummingbird {
namespace fs = std::filesystem;

namespace {

constexpr const char* kWho = "hummingbird sweep: ";

std::string fingerprint(const Sweep& s) {
  uint64_t h = 1469598103934665603ULL;  // FNV-1a over the sweep file and the base scene.
  for (const std::string* text : {&s.text, &s.scene_text}) {
    for (unsigned char c : *text) h = (h ^ c) * 1099511628211ULL;
    h = (h ^ 0xff) * 1099511628211ULL;
  }
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// One row of results.csv, and what sweep.json counts of it.
struct Row {
  std::string text;  // Ends in '\n'.
  int controller = 0;
  std::string status;
  bool success = false;
  double settle_time = -1;
  bool failure() const { return status != "completed" || !success; }
};

std::string csv_safe(std::string s) {
  for (char& c : s)
    if (c == ',' || c == '\n' || c == '\r' || c == '"') c = '_';
  return s;
}

nlohmann::json resolved_sweep(const Sweep& s, const std::vector<std::unique_ptr<ControllerPlugin>>& plugins) {
  nlohmann::json j;
  j["name"] = s.name;
  j["file"] = s.path;
  j["scene"] = s.scene_path;
  j["controllers"] = nlohmann::json::array();
  for (const auto& p : plugins) j["controllers"].push_back({{"name", p->name()}, {"path", p->path()}});
  j["vary"] = nlohmann::json::array();
  for (const auto& a : s.axes) {
    nlohmann::json ax{{"key", a.key}};
    if (a.kind == SweepAxis::Kind::kGrid)
      ax["grid"] = {{"from", a.a}, {"to", a.b}, {"count", a.count}};
    else if (a.kind == SweepAxis::Kind::kUniform)
      ax["uniform"] = {a.a, a.b};
    else
      ax["normal"] = {{"mean", a.a}, {"std", a.b}};
    j["vary"].push_back(ax);
  }
  if (s.random) {
    j["samples"] = s.samples;
    j["seed"] = s.seed;
  }
  j["order"] = s.random ? "index = controller * samples + sample"
                        : "index = controller * points + point; the last axis varies fastest";
  nlohmann::json plant = nlohmann::json::object();
  for (const auto& [k, v] : s.plant_vehicle) plant[k] = v;
  j["plant"] = {{"vehicle", plant}};
  j["success"] = {{"position", s.success.position}, {"angle", s.success.angle}, {"by", s.success.by}};
  j["points"] = s.points();
  j["flights"] = s.flights();
  return j;
}

}  // namespace

int cmd_sweep(const SweepArgs& args, const std::string& exe_dir) {
  // 1. Everything that can be bad input, before any flight.
  Sweep sweep;
  std::vector<std::unique_ptr<ControllerPlugin>> plugins;
  try {
    sweep = load_sweep(args.sweep);
  } catch (const InputError& e) {
    std::cerr << kWho << e.what() << "\n";
    return kExitBadInput;
  }
  const long points = sweep.points();
  for (size_t c = 0; c < sweep.controllers.size(); ++c) {
    const SweepController& sc = sweep.controllers[c];
    const std::string name = sc.plugin.empty() ? sweep.base.controller.plugin : sc.plugin;
    const std::string where = sc.plugin.empty() ? sweep.scene_path + ": controller.plugin: "
                                                : sweep.path + ":" + std::to_string(sc.line) + ":" +
                                                      std::to_string(sc.column) + ": controllers[" +
                                                      std::to_string(c) + "]: ";
    try {
      plugins.push_back(std::make_unique<ControllerPlugin>(resolve_plugin(name, exe_dir)));
      const FlightScenes f = make_flight(sweep, static_cast<long>(c) * points);
      guarded_create(*plugins.back(), f.nominal, "sweep");  // Held to the time limit; a stop ends it.
    } catch (const ConfigRejected& e) {
      std::string blame = sweep.scene_path + ": controller.config: ";
      for (size_t i = 0; i < sweep.axes.size(); ++i)
        if (sweep.axes[i].key.rfind("controller.config.", 0) == 0) {
          blame = sweep.path + ":" + std::to_string(sweep.axes[i].line) + ":" +
                  std::to_string(sweep.axes[i].column) + ": vary[" + std::to_string(i) +
                  "].key: " + sweep.axes[i].key + ": ";
          break;
        }
      std::cerr << kWho << blame << e.what() << "\n";
      return kExitBadInput;
    } catch (const PluginLoadError& e) {
      std::cerr << kWho << where << e.what() << "\n";
      return kExitBadInput;
    } catch (const InputError& e) {
      std::cerr << kWho << e.what() << "\n";
      return kExitBadInput;
    }
    // results.csv and sweep.json tell controllers apart by the name the plugin reports.
    for (size_t other = 0; other + 1 < plugins.size(); ++other)
      if (plugins[other]->name() == plugins.back()->name()) {
        std::cerr << kWho << where << "controller '" << plugins.back()->name() << "' ("
                  << plugins.back()->path() << ") has the same name as controllers[" << other << "] ("
                  << plugins[other]->path() << "); the results could not tell them apart\n";
        return kExitBadInput;
      }
  }
  if (const int sig = stop_signal()) return 128 + sig;
  std::unique_ptr<OutputFolder> folder;
  std::unique_ptr<ReservedFile> sweep_json;
  try {
    folder = std::make_unique<OutputFolder>(
        args.out.empty() ? "output/" + sweep.name : args.out, "sweep", args.force,
        std::vector<std::string>{"results.csv", "sweep.json", "flights/", "plots/"});
    sweep_json = std::make_unique<ReservedFile>(folder->staging(), "sweep.json");
  } catch (const OutputError& e) {
    std::cerr << kWho << e.what() << "\n";
    return kExitBadInput;
  }
  const std::string& shown = folder->shown();

  std::string header = "index,controller";
  for (const auto& a : sweep.axes) header += "," + a.key;
  header +=
      ",status,success,settle_time,final_position_error,final_angle_error,max_tilt,peak_sigma,"
      "saturation_fraction,integrator_steps\n";
  const std::string print_fp = fingerprint(sweep);

  // 2. --resume: the finished rows of the previous results in this (our) folder.
  std::map<long, Row> rows;
  long resumed = 0;
  if (args.resume) {
    const std::string prev_csv = folder->target() + "/results.csv",
                      prev_json = folder->target() + "/sweep.json";
    std::ifstream in(prev_csv);
    if (in) {
      std::string fp;
      try {
        std::ifstream js(prev_json);
        fp = nlohmann::json::parse(js).value("fingerprint", "");
      } catch (const std::exception&) {
      }
      std::string line;
      std::getline(in, line);
      if (fp != print_fp || line + "\n" != header) {
        std::cerr << kWho << "--resume: '" << shown
                  << "' holds the results of another sweep (or of this sweep file before it was edited, or "
                     "of another base scene); run without --resume to replace them\n";
        return kExitBadInput;
      }
      const size_t status_col = 2 + sweep.axes.size();
      while (std::getline(in, line)) {
        if (in.eof()) break;  // A last line without '\n' is not a whole row.
        const auto f = split_csv_row(line);
        if (f.size() != status_col + 9) continue;
        char* end = nullptr;
        const long index = std::strtol(f[0].c_str(), &end, 10);
        if (*end || index < 0 || index >= sweep.flights()) continue;
        Row r;
        r.text = line + "\n";
        r.controller = static_cast<int>(index / points);
        r.status = f[status_col];
        r.success = f[status_col + 1] == "1";
        r.settle_time = f[status_col + 2].empty() ? -1 : std::strtod(f[status_col + 2].c_str(), nullptr);
        rows[index] = r;
        std::error_code ec;
        const fs::path kept = fs::path(folder->target()) / "flights" / std::to_string(index);
        if (fs::is_directory(kept, ec)) {
          fs::create_directories(fs::path(folder->staging()) / "flights", ec);
          fs::copy(kept, fs::path(folder->staging()) / "flights" / std::to_string(index),
                   fs::copy_options::recursive, ec);
        }
      }
      resumed = static_cast<long>(rows.size());
    }
  }
  std::vector<long> todo;
  for (long i = 0; i < sweep.flights(); ++i)
    if (!rows.count(i)) todo.push_back(i);

  // 3. The flights.
  std::mutex mutex;  // rows, the counters, flights/, the progress line.
  long failures = 0, finished = 0;
  for (const auto& [i, r] : rows) failures += r.failure();
  const bool progress = args.progress && ::isatty(STDERR_FILENO);
  const auto start = std::chrono::steady_clock::now();
  auto last_progress = start - std::chrono::seconds(1);
  const int jobs =
      args.jobs > 0 ? args.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bool flights_dir = false;
  std::string output_error;  // The first flights/ record that could not be written (a full disk).
  std::vector<std::string> warnings;
  int plot_signal = 0;  // A stop request ended gnuplot (the flights are all written).
  std::vector<std::string> plots_written;

  const auto keep = [&](const Row& row) {
    return args.keep == "all" || (args.keep == "failures" && row.failure());
  };
  const auto make_row = [&](const FlightRecord& rec) {
    Row row;
    row.controller = rec.controller;
    row.status = rec.status;
    row.success = rec.flown && rec.metrics.success;
    row.settle_time = rec.flown ? rec.metrics.settle_time : -1;
    std::string t = std::to_string(rec.index) + "," + csv_safe(plugins[rec.controller]->name());
    for (double v : rec.values) t += "," + format_double(v);
    t += "," + rec.status + "," + (row.success ? "1" : "0");
    if (rec.flown) {
      const FlightMetrics& m = rec.metrics;
      t += "," + (m.settle_time >= 0 ? format_double(m.settle_time) : std::string());
      for (double x :
           {m.final_position_error, m.final_angle_error, m.max_tilt, m.peak_sigma, m.saturation_fraction})
        t += "," + format_double(x);
      t += "," + std::to_string(m.integrator_steps);
    } else {
      t += ",,,,,,,";
    }
    row.text = t + "\n";
    return row;
  };
  // Called with the mutex held.
  const auto record = [&](const FlightRecord& rec, const FlightScenes* f, const RunResult* r) {
    Row row = make_row(rec);
    if (f && r && keep(row)) {
      const fs::path dir = fs::path(folder->staging()) / "flights" / std::to_string(rec.index);
      try {
        std::error_code ec;
        if (!flights_dir) fs::create_directory(fs::path(folder->staging()) / "flights", ec);
        flights_dir = true;
        fs::create_directory(dir, ec);
        if (ec) throw OutputError("cannot create '" + dir.string() + "': " + ec.message());
        {
          CsvWriter csv(dir.string() + "/state.csv");
          for (const Sample& s : r->trajectory) csv.on_sample(s);
        }
        ReservedFile summary(dir.string(), "summary.json");
        summary.write(summary_json(f->plant, plugins[rec.controller]->name(), *r));
      } catch (const OutputError& e) {
        // A flight's record that cannot be written whole is not left half there; the sweep fails.
        std::error_code ec;
        fs::remove_all(dir, ec);
        if (output_error.empty()) output_error = folder->display(e.what());
      }
    }
    failures += row.failure();
    ++finished;
    rows[rec.index] = std::move(row);
    if (progress) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last_progress > std::chrono::milliseconds(200) ||
          finished == static_cast<long>(todo.size())) {
        last_progress = now;
        const double wall = std::chrono::duration<double>(now - start).count();
        const double rate = wall > 0 ? finished / wall : 0;
        const double eta = rate > 0 ? (todo.size() - finished) / rate : 0;
        std::fprintf(stderr, "\r%s: %zu/%ld flights, %ld failures, %.1f flights/s, ETA %ldm %02lds   ",
                     sweep.name.c_str(), rows.size(), sweep.flights(), failures, rate,
                     static_cast<long>(eta) / 60, static_cast<long>(eta) % 60);
      }
    }
  };

  // Writes results.csv and sweep.json and puts the folder in place. Mutex held.
  const auto finish = [&](const std::string& status, const std::string& message) {
    if (progress) std::fprintf(stderr, "\n");
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    nlohmann::json j;
    j["version"] = version();
    j["sweep"] = resolved_sweep(sweep, plugins);
    j["fingerprint"] = print_fp;
    j["status"] = status;
    if (!message.empty()) j["message"] = message;
    j["flights"] = sweep.flights();
    j["done"] = rows.size();
    j["resumed"] = resumed;
    j["flown"] = finished;
    nlohmann::json counts = nlohmann::json::object();
    std::vector<long> ok(plugins.size()), done(plugins.size());
    std::vector<std::vector<double>> settle(plugins.size());
    for (const auto& [i, r] : rows) {
      counts[r.status] = counts.value(r.status, 0) + 1;
      ++done[r.controller];
      ok[r.controller] += r.success;
      if (r.settle_time >= 0) settle[r.controller].push_back(r.settle_time);
    }
    j["counts"] = counts;
    nlohmann::json per = nlohmann::json::object();
    for (size_t c = 0; c < plugins.size(); ++c) {
      nlohmann::json pc;
      pc["done"] = done[c];
      pc["successes"] = ok[c];
      pc["success_rate"] = done[c] ? static_cast<double>(ok[c]) / done[c] : 0.0;
      auto& st = settle[c];
      std::sort(st.begin(), st.end());
      if (!st.empty()) {
        const size_t n = st.size();
        pc["settle_time"] = {{"settled", n},
                             {"min", st.front()},
                             {"median", n % 2 ? st[n / 2] : (st[n / 2 - 1] + st[n / 2]) / 2},
                             {"max", st.back()}};
      } else {
        pc["settle_time"] = {{"settled", 0}};
      }
      per[plugins[c]->name()] = pc;
    }
    j["controllers"] = per;
    j["wall_time_s"] = wall;
    j["flights_per_second"] = wall > 0 ? finished / wall : 0.0;
    j["jobs"] = jobs;
    try {
      RowFile csv((folder->staging() + "/results.csv"), header);
      for (const auto& [i, r] : rows) csv.write_row(r.text.data(), r.text.size());
    } catch (const OutputError& e) {
      std::fprintf(stderr, "%s%s; nothing was put in place, '%s' is as before\n", kWho, e.what(),
                   shown.c_str());
      return false;
    }
    // The maps, from the results.csv just written; only for a whole sweep.
    if (status == "completed") {
      std::vector<std::string> names;
      for (const auto& p : plugins) names.push_back(p->name());
      const PlotResult p = write_sweep_plots(sweep, names, folder->staging());
      if (!p.error.empty()) {
        std::fprintf(stderr, "%s%s; nothing was put in place, '%s' is as before\n", kWho,
                     folder->display(p.error).c_str(), shown.c_str());
        return false;
      }
      for (const auto& w : p.warnings) warnings.push_back(folder->display(w));
      if (p.stop_signal) {
        plot_signal = p.stop_signal;
        warnings.push_back(stop_message(p.stop_signal, "while plotting; the plots are incomplete"));
      }
      for (const auto& f : sweep_plot_files(sweep, names))
        if (fs::exists(fs::path(folder->staging()) / f)) plots_written.push_back(f);
    }
    j["plots"] = plots_written;
    j["warnings"] = warnings;
    try {
      sweep_json->write(j);
      for (const auto& w : folder->commit()) std::fprintf(stderr, "%swarning: %s\n", kWho, w.c_str());
    } catch (const OutputError& e) {
      std::fprintf(stderr, "%s%s\n", kWho, e.what());
      return false;
    }
    for (const auto& w : warnings) std::fprintf(stderr, "%swarning: %s\n", kWho, w.c_str());
    std::printf(
        "%s: %s, %zu of %ld flights (%ld failures), %ld flown in %.3f s wall (%.2f flights/s, %d jobs)\n",
        sweep.name.c_str(), status.c_str(), rows.size(), sweep.flights(), failures, finished, wall,
        wall > 0 ? finished / wall : 0.0, jobs);
    std::printf(
        "outputs: %s/results.csv, %s/sweep.json%s%s\n", shown.c_str(), shown.c_str(),
        flights_dir || fs::exists(folder->target() + "/flights") ? (", " + shown + "/flights/").c_str() : "",
        plots_written.empty() ? "" : (", " + shown + "/plots/").c_str());
    std::fflush(stdout);
    return true;
  };

  RunnerOptions opts;
  opts.jobs = jobs;
  opts.on_done = [&](const FlightRecord& rec, const FlightScenes* f, const RunResult* r) {
    std::lock_guard<std::mutex> lock(mutex);
    record(rec, f, r);
  };
  // A controller stuck in update(): its thread cannot be given back, so the sweep ends here with
  // every finished flight written (and the stuck one, as controller_error, unless it was a stop).
  opts.on_hung = [&](const FlightRecord& rec, const FlightScenes& f, const RunResult& so_far, int signal) {
    std::lock_guard<std::mutex> lock(mutex);
    std::string message;
    if (signal) {
      message = "flight " + std::to_string(rec.index) + ": " + so_far.message;
    } else {
      record(rec, &f, &so_far);
      message = "flight " + std::to_string(rec.index) + ": controller '" + plugins[rec.controller]->name() +
                "': " + so_far.message +
                "; the sweep stops here (the stuck call cannot be ended): --resume "
                "flies the remaining flights";
    }
    std::fprintf(stderr, "%s%s%s\n", progress ? "\n" : "", kWho, message.c_str());
    const bool written = finish(signal ? "interrupted" : "stopped", message);
    std::fflush(stdout);
    std::_Exit(signal ? 128 + signal : (written ? kExitRunFailed : kExitRunFailed));
  };
  std::vector<const ControllerPlugin*> raw;
  for (const auto& p : plugins) raw.push_back(p.get());
  const RunnerSummary summary = run_flights(sweep, raw, todo, opts);

  std::lock_guard<std::mutex> lock(mutex);
  if (summary.signal) {
    const std::string message = stop_message(summary.signal, "after " + std::to_string(rows.size()) + " of " +
                                                                 std::to_string(sweep.flights()) +
                                                                 " flights; --resume flies the rest");
    std::fprintf(stderr, "%s%s%s\n", progress ? "\n" : "", kWho, message.c_str());
    if (!finish("interrupted", message)) return kExitRunFailed;
    return 128 + summary.signal;
  }
  if (!output_error.empty()) {
    std::fprintf(stderr, "%s%s%s\n", progress ? "\n" : "", kWho, output_error.c_str());
    finish("output_error", output_error);
    return kExitRunFailed;
  }
  if (!finish("completed", "")) return kExitRunFailed;
  return plot_signal ? 128 + plot_signal : kExitOk;
}

}  // namespace hummingbird
