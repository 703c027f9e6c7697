// `hummingbird sweep`: reads the sweep file (src/sweep), loads each controller plugin once, checks
// everything that can be bad input before the first flight (exit 2 leaves no result), flies the
// flights on a thread pool (src/sweep/runner.h) and writes results.csv (one row per flight in index
// order, full precision, no wall times: byte-identical for any --jobs), sweep.json and flights/<i>/
// into an OutputFolder, as `run` does. A stop request keeps every finished flight; --resume flies
// only the missing ones.
//
// Under mpirun or srun (src/cluster) the same command runs on every rank: each rank checks the input,
// rank 0 alone owns the output folder and hands out the flights to fly as the ranks ask for them
// (each rank with its own thread pool), and the other ranks stream their finished rows
// and kept flights to it. The flights run on a thread of their own; the main thread of each rank
// does all the messaging (MPI_THREAD_FUNNELED), the progress line and, on rank 0, the writing.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "app/commands.h"
#include "app/output_folder.h"
#include "app/outputs.h"
#include "app/prepare.h"
#include "app/std_streams.h"
#include "app/sweep_plots.h"
#include "cluster/cluster.h"
#include "flight/stop.h"
#include "sweep/runner.h"
#include "sweep/sweep.h"

namespace hummingbird {
namespace fs = std::filesystem;

namespace {

constexpr const char* kWho = "hummingbird sweep: ";
constexpr const char* kJournal = "journal.csv";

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

// A whole results.csv row (without its '\n') read back: for --resume, and from another rank.
std::optional<Row> parse_row(const std::string& line, const Sweep& sweep) {
  const size_t status_col = 2 + sweep.axes.size();
  const auto f = split_csv_row(line);
  if (f.size() != status_col + 9) return std::nullopt;
  char* end = nullptr;
  const long index = std::strtol(f[0].c_str(), &end, 10);
  if (*end || f[0].empty() || index < 0 || index >= sweep.flights()) return std::nullopt;
  Row r;
  r.text = line + "\n";
  r.controller = static_cast<int>(index / sweep.points());
  r.status = f[status_col];
  r.success = f[status_col + 1] == "1";
  r.settle_time = f[status_col + 2].empty() ? -1 : std::strtod(f[status_col + 2].c_str(), nullptr);
  return r;
}
long row_index(const std::string& text) { return std::strtol(text.c_str(), nullptr, 10); }

// flights/<index>/ of one flight: its state.csv and summary.json, whole or not at all.
void write_flight_record(const fs::path& dir, const FlightScenes& f, const std::string& controller,
                         const RunResult& r) {
  std::error_code ec;
  fs::create_directory(dir, ec);
  if (ec) throw OutputError("cannot create '" + dir.string() + "': " + ec.message());
  {
    CsvWriter csv(dir.string() + "/state.csv");
    for (const Sample& s : r.trajectory) csv.on_sample(s);
  }
  ReservedFile summary(dir.string(), "summary.json");
  summary.write(summary_json(f.plant, controller, r));
}

std::string read_whole(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  if (!in && !in.eof()) throw OutputError("cannot read '" + path.string() + "'");
  return ss.str();
}

// What the ranks say to each other (MPI tags).
enum Tag : int {
  kRowsTag = 1,  // rank -> 0: finished rows of results.csv, each ending in '\n'.
  kFileTag = 2,  // rank -> 0: "<index>\n<name>\n<bytes>", one file of flights/<index>/.
  kDoneTag = 3,  // rank -> 0: "<signal>\n<message>": the rank has sent everything and is leaving.
  kStopTag = 4,  // 0 -> rank: stop taking flights (a stop request, or a stuck controller elsewhere).
  kWantTag = 5,  // rank -> 0: "<n>": n more flights, please.
  kWorkTag = 6,  // 0 -> rank: the indices handed out, one per line; none: there are no more.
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

namespace {

// Everything that can be bad input, before any flight: the sweep file, the base scene, each
// controller plugin (opened once) and its create() on the first flight. The message, or "".
// *stage: what it was doing, for the message of a stop request.
std::string check_input(const SweepArgs& args, const std::string& exe_dir, Sweep& sweep,
                        std::vector<std::unique_ptr<ControllerPlugin>>& plugins, std::string* stage) {
  try {
    *stage = "while reading the sweep file and its scene";
    sweep = load_sweep(args.sweep);
  } catch (const InputError& e) {
    return e.what();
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
      *stage = "while loading controller '" + name + "'";
      plugins.push_back(std::make_unique<ControllerPlugin>(resolve_plugin(name, exe_dir)));
      *stage = "inside the create() of controller '" + name + "'";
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
      return blame + e.what();
    } catch (const PluginLoadError& e) {
      return where + e.what();
    } catch (const InputError& e) {
      return e.what();
    }
    // results.csv and sweep.json tell controllers apart by the name the plugin reports.
    for (size_t other = 0; other + 1 < plugins.size(); ++other)
      if (plugins[other]->name() == plugins.back()->name()) {
        return where + "controller '" + plugins.back()->name() + "' (" + plugins.back()->path() +
               ") has the same name as controllers[" + std::to_string(other) + "] (" +
               plugins[other]->path() + "); the results could not tell them apart";
      }
  }
  return "";
}

}  // namespace

int cmd_sweep(const SweepArgs& args, const std::string& exe_dir) {
  Cluster& cluster = Cluster::init();
  const bool root = cluster.rank() == 0;
  const int ranks = cluster.size();
  // A collective verdict: every rank reaches it, rank 0 decides, all act alike. code 0 goes on.
  const auto agree = [&](int code, const std::string& message) {
    if (!cluster.distributed()) {
      if (!message.empty()) std::cerr << kWho << message << "\n";
      return code;
    }
    const std::vector<std::string> all = cluster.gather(std::to_string(code) + "\n" + message);
    std::string verdict = "0\n";
    if (root) {
      for (int r = 0; r < ranks; ++r) {
        const std::string& m = all[r];
        if (std::atoi(m.c_str()) == 0) continue;
        const std::string text = m.substr(m.find('\n') + 1);
        if (!text.empty()) std::cerr << kWho << (r ? "rank " + std::to_string(r) + ": " : "") << text << "\n";
        verdict = m.substr(0, m.find('\n')) + "\n";
        break;
      }
    }
    cluster.broadcast(verdict);
    return std::atoi(verdict.c_str());
  };

  // 1. Everything that can be bad input, on every rank (a rank may see other files).
  Sweep sweep;
  std::vector<std::unique_ptr<ControllerPlugin>> plugins;
  {
    std::string stage;
    std::string problem = check_input(args, exe_dir, sweep, plugins, &stage);
    int code = problem.empty() ? 0 : kExitBadInput;
    if (const int sig = stop_signal()) {  // Also when it cut a read short: that is no bad input.
      code = 128 + sig;
      problem = stop_message(sig, stage + ", before the first flight; nothing was written");
    }
    if (const int verdict = agree(code, problem)) return verdict;
  }
  // 2. Rank 0: the output folder and, with --resume, the finished rows already in it. Then every
  // rank learns which flights are left.
  std::unique_ptr<OutputFolder> folder;
  std::unique_ptr<ReservedFile> sweep_json;
  std::string shown;
  std::string header = "index,controller";
  for (const auto& a : sweep.axes) header += "," + a.key;
  header +=
      ",status,success,settle_time,final_position_error,final_angle_error,max_tilt,peak_sigma,"
      "saturation_fraction,integrator_steps\n";
  const std::string print_fp = fingerprint(sweep);
  std::map<long, Row> rows;
  long resumed = 0;
  std::vector<long> todo;
  // Rank 0 appends every finished row here as it comes (one write each), so a sweep killed outright
  // leaves them for --resume; removed before results.csv is written.
  std::unique_ptr<RowFile> journal;
  const auto open_output = [&](std::string& problem) -> int {
    try {
      folder = std::make_unique<OutputFolder>(
          args.out.empty() ? "output/" + sweep.name : args.out, "sweep", args.force,
          std::vector<std::string>{"results.csv", "sweep.json", "flights/", "plots/"}, 64,
          /*keep_stale=*/true);
      sweep_json = std::make_unique<ReservedFile>(folder->staging(), "sweep.json");
      journal = std::make_unique<RowFile>(folder->staging() + "/" + kJournal, "# " + print_fp + "\n" + header);
    } catch (const OutputError& e) {
      problem = e.what();
      return kExitBadInput;
    } catch (const StopRequested& e) {
      problem = stop_message(
          e.signal, "while examining the output folder, before the first flight; nothing was written");
      return 128 + e.signal;
    }
    shown = folder->shown();

    // --resume: the finished rows of the previous results in this (our) folder.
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
          problem = "--resume: '" + shown +
                    "' holds the results of another sweep (or of this sweep file before it was edited, or "
                    "of another base scene); run without --resume to replace them";
          return kExitBadInput;
        }
        while (std::getline(in, line)) {
          if (in.eof()) break;  // A last line without '\n' is not a whole row.
          const std::optional<Row> r = parse_row(line, sweep);
          if (!r) continue;
          const long index = row_index(line);
          rows[index] = *r;
          std::error_code ec;
          const fs::path kept = fs::path(folder->target()) / "flights" / std::to_string(index);
          if (fs::is_directory(kept, ec)) {
            fs::create_directories(fs::path(folder->staging()) / "flights", ec);
            fs::copy(kept, fs::path(folder->staging()) / "flights" / std::to_string(index),
                     fs::copy_options::recursive, ec);
          }
        }
      }
      // The journals of killed runs of this sweep into this folder (SIGKILL, a dead machine): their
      // rows are finished flights too, with their kept flights/<index>/ when those are whole.
      for (const std::string& stale : folder->stale()) {
        std::ifstream jin(stale + "/" + kJournal);
        std::string first, second, line;
        if (!std::getline(jin, first) || first != "# " + print_fp || !std::getline(jin, second) ||
            second + "\n" != header)
          continue;
        while (std::getline(jin, line)) {
          if (jin.eof()) break;  // Cut by the kill.
          std::optional<Row> r = parse_row(line, sweep);
          const long index = row_index(line);
          if (!r || rows.count(index)) continue;
          std::error_code ec;
          const fs::path kept = fs::path(stale) / "flights" / std::to_string(index);
          if (fs::exists(kept, ec)) {
            if (!fs::is_regular_file(kept / "state.csv", ec) || !fs::is_regular_file(kept / "summary.json", ec))
              continue;  // Killed while writing it: fly it again.
            fs::create_directories(fs::path(folder->staging()) / "flights", ec);
            fs::copy(kept, fs::path(folder->staging()) / "flights" / std::to_string(index),
                     fs::copy_options::recursive, ec);
          }
          rows[index] = std::move(*r);
        }
      }
      resumed = static_cast<long>(rows.size());
    }
    for (const auto& [i, r] : rows)
      if (journal) {
        try {
          journal->write_row(r.text.data(), r.text.size());
        } catch (const OutputError&) {
          journal.reset();
        }
      }
    for (long i = 0; i < sweep.flights(); ++i)
      if (!rows.count(i)) todo.push_back(i);
    return 0;
  };

  {
    int code = 0;
    std::string problem;
    if (root) code = open_output(problem);
    if (const int verdict = agree(code, problem)) return verdict;
  }
  // The flights left are handed out by rank 0 as ranks ask (a few at a time, kept ahead of each
  // rank's threads), so a rank whose flights end early takes more: the split never changes what a
  // flight computes, only who flies it.
  std::atomic<size_t> cursor{0};  // Rank 0: the next of todo to hand out.
  const auto take = [&](long* index) {
    const size_t k = cursor.fetch_add(1);
    if (k >= todo.size()) return false;
    *index = todo[k];
    return true;
  };
  std::mutex work_mutex;          // Another rank: the flights rank 0 handed to it.
  std::condition_variable work_cv;
  std::deque<long> work;
  bool work_exhausted = false;    // Rank 0 has none left for this rank (or a stop).
  bool work_asked = false;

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
  // Rank 0, mutex held: the progress line, at most five times a second.
  const auto show_progress = [&] {
    if (!progress) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_progress > std::chrono::milliseconds(200) || finished == static_cast<long>(todo.size())) {
      last_progress = now;
      const double wall = std::chrono::duration<double>(now - start).count();
      const double rate = wall > 0 ? finished / wall : 0;
      const double eta = rate > 0 ? (todo.size() - finished) / rate : 0;
      std::fprintf(stderr, "\r%s: %zu/%ld flights, %ld failures, %.1f flights/s, ETA %ldm %02lds   ",
                   sweep.name.c_str(), rows.size(), sweep.flights(), failures, rate,
                   static_cast<long>(eta) / 60, static_cast<long>(eta) % 60);
    }
  };
  // Rank 0, mutex held: one finished row, of this rank's pool or sent by another rank.
  const auto add_row = [&](long index, Row row) {
    if (journal) {
      try {
        journal->write_row(row.text.data(), row.text.size());
      } catch (const OutputError& e) {  // results.csv is still written at the end, if it can be.
        warnings.push_back(folder->display(e.what()) + "; finished flights are no longer journaled");
        journal.reset();
      }
    }
    failures += row.failure();
    ++finished;
    rows[index] = std::move(row);
    show_progress();
  };
  // Another rank keeps its flights/<index>/ in a scratch folder of its own until they are sent.
  std::string scratch;
  if (!root) {
    std::string tmpl = (fs::temp_directory_path() / "hummingbird-rank-XXXXXX").string();
    if (::mkdtemp(tmpl.data())) scratch = tmpl;
  }
  std::string outbox_rows;                 // Another rank: rows not sent yet. Mutex held.
  std::vector<std::string> outbox_files;   // Another rank: kFileTag messages not sent yet.
  // Mutex held: a finished flight of this rank.
  const auto record = [&](const FlightRecord& rec, const FlightScenes* f, const RunResult* r) {
    Row row = make_row(rec);
    if (f && r && keep(row)) {
      const std::string name = std::to_string(rec.index);
      const fs::path dir = root ? fs::path(folder->staging()) / "flights" / name : fs::path(scratch) / name;
      try {
        std::error_code ec;
        if (root && !flights_dir) fs::create_directory(fs::path(folder->staging()) / "flights", ec);
        flights_dir = true;
        if (!root && scratch.empty()) throw OutputError("cannot make a scratch folder for kept flights");
        write_flight_record(dir, *f, plugins[rec.controller]->name(), *r);
        if (!root)
          for (const char* file : {"state.csv", "summary.json"})
            outbox_files.push_back(name + "\n" + file + "\n" + read_whole(dir / file));
      } catch (const OutputError& e) {
        // A flight's record that cannot be written whole is not left half there; the sweep fails.
        if (output_error.empty())
          output_error = root ? folder->display(e.what())
                              : "rank " + std::to_string(cluster.rank()) + ": " + e.what();
      }
      std::error_code ec;
      if (!root || !output_error.empty()) fs::remove_all(dir, ec);
    }
    if (root) {
      add_row(rec.index, std::move(row));
    } else {
      outbox_rows += row.text;
      ++finished;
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
    j["ranks"] = ranks;
    if (cluster.distributed()) j["mpi"] = Cluster::library();
    journal.reset();
    std::error_code journal_ec;
    fs::remove(folder->staging() + "/" + kJournal, journal_ec);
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
      folder->drop_stale();  // Their rows are in the results now (with --resume), or replaced.
    } catch (const OutputError& e) {
      std::fprintf(stderr, "%s%s\n", kWho, e.what());
      return false;
    }
    for (const auto& w : warnings) std::fprintf(stderr, "%swarning: %s\n", kWho, w.c_str());
    std::printf(
        "%s: %s, %zu of %ld flights (%ld failures), %ld flown in %.3f s wall (%.2f flights/s, %d jobs%s)\n",
        sweep.name.c_str(), status.c_str(), rows.size(), sweep.flights(), failures, finished, wall,
        wall > 0 ? finished / wall : 0.0, jobs,
        ranks > 1 ? (" on each of " + std::to_string(ranks) + " ranks").c_str() : "");
    std::printf(
        "outputs: %s/results.csv, %s/sweep.json%s%s\n", shown.c_str(), shown.c_str(),
        flights_dir || fs::exists(folder->target() + "/flights") ? (", " + shown + "/flights/").c_str() : "",
        plots_written.empty() ? "" : (", " + shown + "/plots/").c_str());
    std::fflush(stdout);
    return true;
  };

  // A stuck controller call (its thread cannot be given back): the first one's message, and whether
  // a stop request caused it. The main thread then ends the sweep with every finished flight.
  std::string stuck;
  int stuck_signal = 0;
  std::condition_variable wake;  // The main thread: a flight ended, the pool ended, or one is stuck.
  bool flying = true;
  std::atomic<bool> halt{false};  // Take no new flights (another rank's controller is stuck).
  RunnerOptions opts;
  opts.jobs = jobs;
  opts.halt = &halt;
  if (root) {
    opts.next = take;
  } else {
    opts.next = [&](long* index) {
      std::unique_lock<std::mutex> lock(work_mutex);
      for (;;) {
        if (!work.empty()) {
          *index = work.front();
          work.pop_front();
          return true;
        }
        if (work_exhausted || stop_signal() || halt) return false;
        work_cv.wait_for(lock, std::chrono::milliseconds(20));
      }
    };
  }
  opts.on_done = [&](const FlightRecord& rec, const FlightScenes* f, const RunResult* r) {
    std::lock_guard<std::mutex> lock(mutex);
    record(rec, f, r);
    wake.notify_one();
  };
  opts.on_hung = [&](const FlightRecord& rec, const FlightScenes& f, const RunResult& so_far, int signal) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      std::string message = "flight " + std::to_string(rec.index) + ": ";
      if (signal) {
        message += so_far.message;
      } else {
        record(rec, &f, &so_far);
        message += "controller '" + plugins[rec.controller]->name() + "': " + so_far.message +
                   "; the sweep stops here (the stuck call cannot be ended): --resume flies the remaining "
                   "flights";
      }
      if (stuck.empty()) {
        stuck = message;
        stuck_signal = signal;
      }
      wake.notify_one();
    }
    for (;;) ::pause();  // The main thread writes what is done and ends the process.
  };
  std::vector<const ControllerPlugin*> raw;
  for (const auto& p : plugins) raw.push_back(p.get());
  RunnerSummary summary;
  std::thread pool([&] {
    summary = run_flights(sweep, raw, {}, opts);
    std::lock_guard<std::mutex> lock(mutex);
    flying = false;
    wake.notify_one();
  });

  // The main thread: messages between ranks, until every rank has reported or the wait after a stop
  // is over. A rank that never reports (it died) leaves its unfinished flights missing.
  constexpr auto kGatherGrace = std::chrono::seconds(3);
  std::vector<char> reported(static_cast<size_t>(ranks), 0);
  reported[0] = 1;
  int left = ranks - 1;
  bool stop_sent = false;
  std::chrono::steady_clock::time_point deadline{};
  std::string remote_failure;  // A rank's output error or stuck controller, as it said it.
  bool remote_stuck = false;
  auto last_send = std::chrono::steady_clock::now();
  for (;;) {
    std::unique_lock<std::mutex> lock(mutex);
    wake.wait_for(lock, std::chrono::milliseconds(20));
    const bool own_over = !flying || !stuck.empty();
    if (root) {
      int from = 0, tag = 0;
      std::string bytes;
      while (cluster.poll(&from, &tag, &bytes)) {
        if (tag == kRowsTag) {
          std::istringstream in(bytes);
          for (std::string line; std::getline(in, line);)
            if (std::optional<Row> r = parse_row(line, sweep)) add_row(row_index(line), std::move(*r));
        } else if (tag == kFileTag) {
          const size_t a = bytes.find('\n'), b = bytes.find('\n', a + 1);
          const std::string index = bytes.substr(0, a), file = bytes.substr(a + 1, b - a - 1);
          const fs::path dir = fs::path(folder->staging()) / "flights" / index;
          try {
            std::error_code ec;
            fs::create_directories(dir, ec);
            flights_dir = true;
            ReservedFile out(dir.string(), file, bytes.size() - b - 1);
            out.write(bytes.substr(b + 1));
          } catch (const OutputError& e) {
            std::error_code ec;
            fs::remove_all(dir, ec);
            if (output_error.empty()) output_error = folder->display(e.what());
          }
        } else if (tag == kWantTag) {
          // A rank asks for n more flights: none once a stop went out.
          std::string reply;
          const long n = std::max(1L, std::atol(bytes.c_str()));
          long index = 0;
          for (long k = 0; k < n && !stop_sent && !halt && !stop_signal() && take(&index); ++k)
            reply += std::to_string(index) + "\n";
          lock.unlock();
          cluster.send(from, kWorkTag, reply);
          lock.lock();
        } else if (tag == kDoneTag && from > 0 && !reported[from]) {
          reported[from] = 1;
          --left;
          std::istringstream in(bytes);
          std::string signal_text, kind, message;
          std::getline(in, signal_text);
          std::getline(in, kind);
          std::getline(in, message, '\0');
          if (kind != "ok" && remote_failure.empty()) {
            remote_failure = message;
            remote_stuck = kind == "stuck";
          }
        }
      }
      if (cluster.distributed() && !stop_sent && (stop_signal() || !stuck.empty() || remote_stuck)) {
        stop_sent = true;
        deadline = std::chrono::steady_clock::now() + kGatherGrace;
        if (remote_stuck) halt = true;
        for (int r = 1; r < ranks; ++r)
          if (!reported[r]) cluster.send(r, kStopTag, std::to_string(stuck.empty() ? stop_signal() : 0));
      }
      if (own_over && left == 0) break;
      if (stop_sent && std::chrono::steady_clock::now() > deadline) break;
    } else {
      int from = 0, tag = 0;
      std::string bytes;
      while (cluster.poll(&from, &tag, &bytes)) {
        if (tag == kStopTag) {
          const int signal = std::atoi(bytes.c_str());
          if (signal) request_stop(signal);
          halt = true;
        } else if (tag == kWorkTag) {
          std::lock_guard<std::mutex> wl(work_mutex);
          std::istringstream in(bytes);
          long count = 0;
          for (long i; in >> i; ++count) work.push_back(i);
          if (count == 0) work_exhausted = true;
          work_asked = false;
          work_cv.notify_all();
        }
      }
      {
        // Keep twice this rank's threads of flights in hand.
        std::unique_lock<std::mutex> wl(work_mutex);
        const long want = 2L * jobs - static_cast<long>(work.size());
        if (!work_asked && !work_exhausted && want > 0 && !halt && !stop_signal()) {
          work_asked = true;
          wl.unlock();
          lock.unlock();
          cluster.send(0, kWantTag, std::to_string(want));
          lock.lock();
        }
      }
      if (halt || stop_signal()) work_cv.notify_all();
      const auto now = std::chrono::steady_clock::now();
      if (own_over || outbox_rows.size() > 64 * 1024 || !outbox_files.empty() ||
          (!outbox_rows.empty() && now - last_send > std::chrono::milliseconds(200))) {
        std::string rows_out = std::move(outbox_rows);
        std::vector<std::string> files_out = std::move(outbox_files);
        outbox_rows.clear();
        outbox_files.clear();
        lock.unlock();  // Sending may wait for rank 0; the flights go on meanwhile.
        if (!rows_out.empty()) cluster.send(0, kRowsTag, rows_out);
        for (const std::string& f : files_out) cluster.send(0, kFileTag, f);
        last_send = now;
        lock.lock();
      }
      if (own_over && outbox_rows.empty() && outbox_files.empty()) {
        const std::string kind = !stuck.empty() ? "stuck" : !output_error.empty() ? "output_error" : "ok";
        const std::string message = !stuck.empty() ? "rank " + std::to_string(cluster.rank()) + ": " + stuck
                                                   : output_error;
        cluster.send(0, kDoneTag, std::to_string(stop_signal()) + "\n" + kind + "\n" + message);
        const bool stuck_here = !stuck.empty();
        lock.unlock();
        std::error_code ec;
        if (!scratch.empty()) fs::remove_all(scratch, ec);
        if (stuck_here) {  // The stuck thread cannot be joined.
          cluster.finalize();
          std::_Exit(kExitOk);
        }
        pool.join();
        return stop_signal() && !halt ? 128 + stop_signal() : kExitOk;
      }
    }
  }

  // Rank 0 from here, mutex held.
  std::unique_lock<std::mutex> lock(mutex);
  std::string missing;
  for (int r = 1; r < ranks; ++r)
    if (!reported[r]) missing += (missing.empty() ? "" : ", ") + std::to_string(r);
  if (!missing.empty()) {
    missing = "rank" + std::string(left > 1 ? "s " : " ") + missing +
              " did not report (killed or dead): the flights it had not sent are missing; --resume flies them";
    std::fprintf(stderr, "%s%s%s\n", progress ? "\n" : "", kWho, missing.c_str());
    warnings.push_back(missing);
  }
  if (!stuck.empty() || remote_stuck) {
    const std::string message = !stuck.empty() ? stuck : remote_failure;
    std::fprintf(stderr, "%s%s%s\n", progress ? "\n" : "", kWho, message.c_str());
    const int signal = !stuck.empty() ? stuck_signal : 0;
    finish(signal ? "interrupted" : "stopped", message);
    const int code = checked_stdout(signal ? 128 + signal : kExitRunFailed, "hummingbird sweep");
    cluster.finalize();
    std::_Exit(code);  // A stuck thread cannot be joined.
  }
  lock.unlock();
  pool.join();
  lock.lock();
  if (output_error.empty() && !remote_failure.empty()) output_error = remote_failure;
  const int signal = stop_signal() ? stop_signal() : summary.signal;
  if (signal || !missing.empty()) {
    const std::string message =
        signal ? stop_message(signal, "after " + std::to_string(rows.size()) + " of " +
                                          std::to_string(sweep.flights()) + " flights; --resume flies the rest")
               : missing;
    if (signal) std::fprintf(stderr, "%s%s%s\n", progress ? "\n" : "", kWho, message.c_str());
    if (!finish("interrupted", message)) return kExitRunFailed;
    return signal ? 128 + signal : kExitRunFailed;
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
