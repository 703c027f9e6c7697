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
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "app/commands.h"
#include "output/output_folder.h"
#include "output/writers.h"
#include "app/prepare.h"
#include "platform/std_streams.h"
#include "platform/supervise.h"
#include "figures/sweep_plots.h"
#include "cluster/cluster.h"
#include "flight/stop.h"
#include "host/plugin_fault.h"
#include "provenance/provenance.h"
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
  std::string verdict;
  bool success = false;
  double settle_time = -1;
  bool failure() const { return status != "completed" || !success; }
};

// The statuses a finished flight's row may carry (an interrupted flight is not finished).
constexpr const char* kRowStatuses[] = {"completed",    "diverged", "controller_error",
                                        "output_error", "rejected", "crashed"};

bool whole_number(const std::string& s) {
  return !s.empty() && s.size() < 19 &&
         std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}
bool number_text(const std::string& s) {
  if (s.empty() || s.size() > 40) return false;
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return *end == 0 && !std::isspace(static_cast<unsigned char>(s[0]));
}

// Whether the fields of a row are one this sweep could have written for its index: the controller's
// name and the axis values exactly as the sweep gives them, a known status and verdict, success 0 or 1
// (1 only for a completed flight, and exactly when the verdict is success), the metrics all numbers
// or all empty (a flight not flown).
bool row_valid(const std::vector<std::string>& f, long index, const Sweep& sweep,
               const std::vector<std::string>& names) {
  const size_t status_col = 2 + sweep.axes.size();
  const int controller = static_cast<int>(index / sweep.points());
  if (controller >= static_cast<int>(names.size()) || f[1] != names[controller]) return false;
  const std::vector<double> values = sweep.values(index % sweep.points());
  for (size_t k = 0; k < values.size(); ++k)
    if (f[2 + k] != format_double(values[k])) return false;
  const std::string& status = f[status_col];
  if (std::find(std::begin(kRowStatuses), std::end(kRowStatuses), status) == std::end(kRowStatuses))
    return false;
  const std::string& verdict = f[status_col + 1];
  if (std::find(kVerdicts.begin(), kVerdicts.end(), verdict) == kVerdicts.end()) return false;
  const std::string& success = f[status_col + 2];
  if (success != "0" && !(success == "1" && status == "completed")) return false;
  if ((success == "1") != (verdict == "success")) return false;
  bool all_empty = true;
  for (size_t k = status_col + 3; k < f.size(); ++k) all_empty = all_empty && f[k].empty();
  if (all_empty) return status != "completed";
  if (!f[status_col + 3].empty() && !number_text(f[status_col + 3])) return false;
  for (size_t k = status_col + 4; k + 1 < f.size(); ++k)
    if (!number_text(f[k])) return false;
  return whole_number(f.back());
}

// A whole results.csv row (without its '\n') read back: for --resume, and from another rank. A row
// that is not one this sweep could have written (row_valid), or holds a control character, is none.
std::optional<Row> parse_row(const std::string& line, const Sweep& sweep,
                             const std::vector<std::string>& names) {
  const size_t status_col = 2 + sweep.axes.size();
  if (std::any_of(line.begin(), line.end(),
                  [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }))
    return std::nullopt;
  const auto f = split_csv_row(line);
  if (f.size() != status_col + 10 || !whole_number(f[0]) || (f[0].size() > 1 && f[0][0] == '0'))
    return std::nullopt;
  const long index = std::strtol(f[0].c_str(), nullptr, 10);
  if (index < 0 || index >= sweep.flights() || !row_valid(f, index, sweep, names)) return std::nullopt;
  Row r;
  r.text = line + "\n";
  r.controller = static_cast<int>(index / sweep.points());
  r.status = f[status_col];
  r.verdict = f[status_col + 1];
  r.success = f[status_col + 2] == "1";
  r.settle_time = f[status_col + 3].empty() ? -1 : std::strtod(f[status_col + 3].c_str(), nullptr);
  return r;
}
long row_index(const std::string& text) { return std::strtol(text.c_str(), nullptr, 10); }

// flights/<index>/ of one flight: its state.csv and summary.json, whole or not at all.
void write_flight_record(const fs::path& dir, const FlightScenes& f, const std::string& controller,
                         const RunResult& r, const nlohmann::json& provenance) {
  std::error_code ec;
  fs::create_directory(dir, ec);
  if (ec) throw OutputError("cannot create '" + dir.string() + "': " + ec.message());
  {
    CsvWriter csv(dir.string() + "/state.csv");
    for (const Sample& s : r.trajectory) csv.on_sample(s);
  }
  ReservedFile summary(dir.string(), "summary.json");
  nlohmann::json j = summary_json(f.plant, controller, r);
  j["provenance"] = provenance;
  summary.write(j);
}

std::string read_whole(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  if (!in && !in.eof()) throw OutputError("cannot read '" + path.string() + "'");
  return ss.str();
}

// --keep failures keeps flights/<index>/ for this many failing flights at most: those of lowest
// index, whatever order they finish in, so flights/ is the same for any --jobs, ranks and --resume.
constexpr size_t kMaxKeptFailures = 100;

// The failing flights that have a folder: admit() says whether flight `index` gets one (again true
// for the same index, for its second file from another rank) and, when a kept one of higher index
// must go to make room, sets *evict to it (else -1). A flight refused or evicted is never admitted.
class KeptFailures {
 public:
  bool admit(long index, long* evict) {
    *evict = -1;
    if (kept_.count(index)) return true;
    if (dropped_.count(index)) return false;
    if (kept_.size() >= kMaxKeptFailures && index > *kept_.rbegin()) {
      dropped_.insert(index);
      return false;
    }
    kept_.insert(index);
    if (kept_.size() > kMaxKeptFailures) {
      *evict = *kept_.rbegin();
      kept_.erase(*evict);
      dropped_.insert(*evict);
    }
    return true;
  }

 private:
  std::set<long> kept_, dropped_;
};

// Bytes of one state.csv row, about: 21 columns of shortest round-trip numbers (measured on the
// hover flight: 515 085 bytes for its header and 1001 rows).
constexpr double kStateRowBytes = 515;

// A size in megabytes as "0.516 MB", "51.6 MB" or "1.1 GB".
std::string size_text(double mb) {
  char buf[32];
  if (mb >= 1000)
    std::snprintf(buf, sizeof buf, "%.1f GB", mb / 1000);
  else
    std::snprintf(buf, sizeof buf, "%.3g MB", mb);
  return buf;
}

// Before the flights: how much flights/ may take (each kept flight's state.csv, from the base
// scene's samples), for a sweep that would otherwise fill a disk unannounced.
void announce_kept_size(const Sweep& sweep, const std::string& keep, const std::string& shown) {
  if (keep == "none") return;
  const long rows = sweep.base.simulation.samples();
  const double flight_mb = rows * kStateRowBytes / 1e6;
  const long n = keep == "all" ? sweep.flights() : std::min<long>(sweep.flights(), kMaxKeptFailures);
  std::fprintf(stderr, "%s%ld flights of about %ld samples; %s/flights/ keeps %s %ld (%s each, up to %s)\n",
               kWho, sweep.flights(), rows, shown.c_str(),
               keep == "all" ? "every flight:" : "the failing flights of lowest index, at most", n,
               size_text(flight_mb).c_str(), size_text(n * flight_mb).c_str());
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
    if (c == ',' || c == '"' || static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '_';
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
  // What the plant flies: a block value an axis overrides is not flown; results.csv has the axis's.
  nlohmann::json plant = nlohmann::json::object(), overridden = nlohmann::json::object();
  for (const auto& [k, v] : s.plant_vehicle) {
    const std::vector<std::string> by = s.axes_overriding(k);
    if (by.empty())
      plant[k] = v;
    else
      overridden[k] = {{"given", v}, {"varied_by", by}};
  }
  j["plant"] = {{"vehicle", plant}};
  if (!overridden.empty()) j["plant"]["overridden"] = overridden;
  j["success"] = {{"position", s.success.position}, {"angle", s.success.angle}, {"by", s.success.by}};
  j["points"] = s.points();
  j["flights"] = s.flights();
  return j;
}

// What this rank flies with: the sweep file and base scene as read, and every plugin file.
Provenance sweep_provenance(const Sweep& s, const std::vector<std::unique_ptr<ControllerPlugin>>& plugins) {
  std::vector<NamedFile> files;
  for (const auto& p : plugins) files.push_back({p->name(), p->path()});
  return collect_provenance(files,
                            {{"sweep file", s.path, &s.text}, {"base scene", s.scene_path, &s.scene_text}});
}

std::string joined(const std::vector<std::string>& phrases) {
  std::string s;
  for (const std::string& p : phrases) s += (s.empty() ? "" : "; ") + p;
  return s;
}

// One line of JSON (a journal's first line, a message between ranks).
std::string json_line(const nlohmann::json& j) {
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

// Every rank (collective): each rank's provenance against rank 0's. On rank 0, the refusal naming
// the first rank that would fly other input ("" when none) and a warning per numeric difference.
std::string check_ranks(Cluster& cluster, const Provenance& own, std::vector<std::string>* warnings) {
  const std::vector<std::string> all = cluster.gather(json_line(to_json(own)));
  std::string refusal;
  for (size_t r = 1; r < all.size(); ++r) {
    Provenance other;
    try {
      other = provenance_from_json(nlohmann::json::parse(all[r]));
    } catch (const std::exception&) {
    }
    const std::string rank = "rank " + std::to_string(r);
    const ProvenanceDiff d = compare_provenance(own, other, "on rank 0", "on " + rank);
    if (!d.refused.empty() && refusal.empty())
      refusal = rank + " would fly other input than rank 0: " + joined(d.refused);
    for (const std::string& w : d.warnings)
      warnings->push_back(rank + " flies with another numeric environment than rank 0: " + w);
  }
  return refusal;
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
    sweep = load_sweep(find_installed(args.sweep, exe_dir, "sweep file"), installed_data_dir(exe_dir));
  } catch (const InputError& e) {
    return e.what();
  }
  if (Cluster::init().rank() == 0)
    for (const auto* list : {&sweep.base.warnings, &sweep.warnings})
      for (const auto& w : *list) std::fprintf(stderr, "%swarning: %s\n", kWho, w.c_str());
  if (!sweep.scene_installed.empty() && Cluster::init().rank() == 0)
    std::fprintf(stderr, "%s'%s' is not there; using the installed scene %s\n", kWho,
                 sweep.scene_installed.c_str(), sweep.scene_path.c_str());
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
  // Every rank flies the same bytes as rank 0 (sweep file, base scene, plugins, program), or none flies.
  const Provenance provenance = sweep_provenance(sweep, plugins);
  std::vector<std::string> provenance_warnings;  // Numeric environments that differ: sweep.json's warnings.
  if (cluster.distributed()) {
    const std::string problem = check_ranks(cluster, provenance, &provenance_warnings);
    if (const int verdict = agree(problem.empty() ? 0 : kExitBadInput, problem)) return verdict;
  }
  // flights/<i>/summary.json: the provenance with that flight's plugin only.
  std::vector<nlohmann::json> flight_provenance;
  for (size_t c = 0; c < plugins.size(); ++c) {
    Provenance one = provenance;
    one.plugins = {provenance.plugins[c]};
    flight_provenance.push_back(to_json(one));
  }
  // 2. Rank 0: the output folder and, with --resume, the finished rows already in it. Then every
  // rank learns which flights are left.
  std::unique_ptr<OutputFolder> folder;
  std::unique_ptr<ReservedFile> sweep_json;
  std::string shown;
  std::string header = "index,controller";
  for (const auto& a : sweep.axes) header += "," + a.key;
  header +=
      ",status,verdict,success,settle_time,final_position_error,final_angle_error,max_tilt,peak_sigma,"
      "saturation_fraction,integrator_steps\n";
  const std::string print_fp = fingerprint(sweep);
  std::map<long, Row> rows;
  long resumed = 0;
  std::vector<long> todo;
  // Rank 0 appends every finished row here as it comes (one write each), so a sweep killed outright
  // leaves them for --resume; removed only once the results are in place.
  std::unique_ptr<RowFile> journal;
  long journaled = 0;                  // Rows written to it.
  std::vector<std::string> row_names;  // Each controller's name as results.csv gives it.
  for (const auto& p : plugins) row_names.push_back(csv_safe(p->name()));
  const auto keeps = [&](const Row& row) {
    return args.keep == "all" || (args.keep == "failures" && row.failure());
  };
  long invalid_rows = 0;
  // Copies <from>/flights/<index>/ into the staging folder; whether a whole record is there now.
  const auto take_kept = [&](const std::string& from, long index) {
    std::error_code ec;
    const fs::path src = fs::path(from) / "flights" / std::to_string(index);
    if (!fs::is_regular_file(src / "state.csv", ec) || !fs::is_regular_file(src / "summary.json", ec))
      return false;
    const fs::path dst = fs::path(folder->staging()) / "flights" / std::to_string(index);
    fs::create_directories(dst.parent_path(), ec);
    fs::copy(src, dst, fs::copy_options::recursive, ec);
    if (!ec) return true;
    fs::remove_all(dst, ec);
    return false;
  };
  const auto open_output = [&](std::string& problem) -> int {
    try {
      folder = std::make_unique<OutputFolder>(
          args.out.empty() ? "output/" + sweep.name : args.out, "sweep", args.force,
          std::vector<std::string>{"results.csv", "sweep.json", "flights/", "plots/"}, 64,
          /*keep_stale=*/true);
      sweep_json = std::make_unique<ReservedFile>(folder->staging(), "sweep.json");
      journal = std::make_unique<RowFile>(folder->staging() + "/" + kJournal,
                                          "# " + json_line(to_json(provenance)) + "\n" + header);
    } catch (const OutputError& e) {
      problem = e.what();
      return kExitBadInput;
    } catch (const StopRequested& e) {
      problem = stop_message(
          e.signal, "while examining the output folder, before the first flight; nothing was written");
      return 128 + e.signal;
    }
    shown = folder->shown();

    // --resume continues only a run of the same input bytes and program (what its sweep.json or
    // journal recorded at its start): the refusal, or "". Numeric differences are warnings.
    const auto continue_refusal = [&](const nlohmann::json& recorded,
                                      const std::string& source) -> std::string {
      const std::string start = "--resume: '" + shown +
                                "' was started with other input (another sweep, scene, "
                                "plugin or program version): ";
      const std::string end = "; run without --resume to replace its results";
      if (!recorded.is_object() || !recorded.contains("version"))
        return start + source + " records no provenance (written by an older hummingbird)" + end;
      const ProvenanceDiff d =
          compare_provenance(provenance_from_json(recorded), provenance, "when the run started", "now");
      for (const std::string& w : d.warnings) {
        const std::string warning = "--resume: the flights already done (" + source +
                                    ") were flown with another numeric environment: " + w;
        if (std::find(provenance_warnings.begin(), provenance_warnings.end(), warning) ==
            provenance_warnings.end())
          provenance_warnings.push_back(warning);
      }
      return d.refused.empty() ? "" : start + joined(d.refused) + " (as " + source + " records)" + end;
    };
    // --resume: the finished rows of the previous results in this (our) folder.
    if (args.resume) {
      const std::string prev_csv = folder->target() + "/results.csv",
                        prev_json = folder->target() + "/sweep.json";
      std::ifstream in(prev_csv);
      if (in) {
        nlohmann::json recorded;
        try {
          std::ifstream js(prev_json);
          recorded = nlohmann::json::parse(js).value("provenance", nlohmann::json());
        } catch (const std::exception&) {
        }
        problem = continue_refusal(recorded, shown + "/sweep.json");
        if (!problem.empty()) return kExitBadInput;
        std::string line;
        std::getline(in, line);
        if (line + "\n" != header) {
          problem = "--resume: '" + shown +
                    "' holds the results of another sweep (or of this sweep file before it was edited, or "
                    "of another base scene); run without --resume to replace them";
          return kExitBadInput;
        }
        while (std::getline(in, line)) {
          if (in.eof()) break;  // A last line without '\n' is not a whole row.
          const std::optional<Row> r = parse_row(line, sweep, row_names);
          if (!r) {
            ++invalid_rows;
            continue;
          }
          const long index = row_index(line);
          // With --keep all, a flights/<index>/ the user removed is made again by flying it again,
          // except for a controller_error (flying a plugin that ended the process would end it
          // again). --keep failures keeps at most 100 of them, so a missing folder is not a loss.
          if (!take_kept(folder->target(), index) && args.keep == "all" && r->status != "controller_error")
            continue;
          rows[index] = *r;
        }
      }
      // The journals of killed runs of this sweep into this folder (SIGKILL, a dead machine, a full
      // disk at the end): their rows are finished flights too, with their kept flights/<index>/.
      for (const std::string& stale : folder->stale()) {
        std::ifstream jin(stale + "/" + kJournal);
        std::string first, second, line;
        if (!std::getline(jin, first)) continue;  // Killed before its journal began: nothing to take.
        nlohmann::json recorded;
        try {
          if (first.rfind("# ", 0) == 0) recorded = nlohmann::json::parse(first.substr(2));
        } catch (const std::exception&) {
        }
        problem = continue_refusal(recorded, "the journal of a killed run, " + stale + "/" + kJournal);
        if (!problem.empty()) return kExitBadInput;
        if (!std::getline(jin, second) || second + "\n" != header) continue;
        while (std::getline(jin, line)) {
          if (jin.eof()) break;  // Cut by the kill.
          std::optional<Row> r = parse_row(line, sweep, row_names);
          if (!r) {
            ++invalid_rows;
            continue;
          }
          const long index = row_index(line);
          if (rows.count(index)) continue;
          std::error_code ec;
          const fs::path kept = fs::path(stale) / "flights" / std::to_string(index);
          // Killed while writing it (or it cannot be copied): fly it again.
          if (fs::exists(kept, ec) && !take_kept(stale, index)) continue;
          rows[index] = std::move(*r);
        }
      }
      if (invalid_rows)
        std::fprintf(
            stderr,
            "%swarning: --resume: %ld rows of the previous results or journals are not rows "
            "this sweep writes (a wrong index, value, status or number); their flights are flown again\n",
            kWho, invalid_rows);
      resumed = static_cast<long>(rows.size());
    }
    for (const auto& [i, r] : rows)
      if (journal) {
        try {
          journal->write_row(r.text.data(), r.text.size());
          ++journaled;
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
  std::vector<std::string> warnings = provenance_warnings;
  std::vector<std::string> plugin_faults;  // The flights whose plugin ended the (child) process.
  int plot_signal = 0;  // A stop request ended gnuplot (the flights are all written).
  std::vector<std::string> plots_written;

  const auto& keep = keeps;
  KeptFailures kept;  // --keep failures: which of them have a folder (on rank 0: flights/).
  // Mutex held: whether flight `index` (to keep) gets its folder; removes one it pushes out.
  const auto make_room = [&](long index, const fs::path& flights) {
    if (args.keep != "failures") return true;
    long evict = -1;
    const bool in = kept.admit(index, &evict);
    std::error_code ec;
    if (evict >= 0) fs::remove_all(flights / std::to_string(evict), ec);
    return in;
  };
  if (root) {
    // --resume: the folders kept from before count against the cap as new ones do.
    const fs::path flights = fs::path(folder->staging()) / "flights";
    std::vector<long> salvaged;
    std::error_code ec;
    for (fs::directory_iterator it(flights, ec), end; !ec && it != end; it.increment(ec))
      salvaged.push_back(std::atol(it->path().filename().c_str()));
    std::sort(salvaged.begin(), salvaged.end());
    for (long i : salvaged)
      if (!make_room(i, flights)) fs::remove_all(flights / std::to_string(i), ec);
    if (args.progress) announce_kept_size(sweep, args.keep, shown);
  }
  const auto make_row = [&](const FlightRecord& rec) {
    Row row;
    row.controller = rec.controller;
    row.status = rec.status;
    row.verdict = rec.verdict;
    row.success = rec.flown && rec.metrics.success;
    row.settle_time = rec.flown ? rec.metrics.settle_time : -1;
    std::string t = std::to_string(rec.index) + "," + csv_safe(plugins[rec.controller]->name());
    for (double v : rec.values) t += "," + format_double(v);
    t += "," + rec.status + "," + rec.verdict + "," + (row.success ? "1" : "0");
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
        ++journaled;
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
  {
    // Scratch folders of ranks that died (SIGKILL): whoever finds one removes it.
    std::error_code ec;
    const fs::path tmp = fs::temp_directory_path(ec);
    if (!ec) remove_dead_scratch(tmp.string(), "hummingbird-rank-");
    std::string tmpl = (tmp / "hummingbird-rank-XXXXXX").string();
    if (!root && !ec && ::mkdtemp(tmpl.data())) {
      scratch = tmpl;
      mark_scratch(scratch);
    }
  }
  std::string outbox_rows;                 // Another rank: rows not sent yet. Mutex held.
  std::vector<std::string> outbox_files;   // Another rank: kFileTag messages not sent yet.
  // Mutex held: a finished flight of this rank.
  const auto record = [&](const FlightRecord& rec, const FlightScenes* f, const RunResult* r) {
    Row row = make_row(rec);
    if (f && r && keep(row) &&
        make_room(rec.index, root ? fs::path(folder->staging()) / "flights" : fs::path(scratch))) {
      const std::string name = std::to_string(rec.index);
      const fs::path dir = root ? fs::path(folder->staging()) / "flights" / name : fs::path(scratch) / name;
      try {
        std::error_code ec;
        if (root && !flights_dir) fs::create_directory(fs::path(folder->staging()) / "flights", ec);
        flights_dir = true;
        if (!root && scratch.empty()) throw OutputError("cannot make a scratch folder for kept flights");
        write_flight_record(dir, *f, plugins[rec.controller]->name(), *r, flight_provenance[rec.controller]);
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
    j["provenance"] = to_json(provenance);
    j["status"] = status;
    if (!message.empty()) j["message"] = message;
    j["flights"] = sweep.flights();
    j["done"] = rows.size();
    j["resumed"] = resumed;
    j["flown"] = finished;
    nlohmann::json counts = nlohmann::json::object();
    const auto no_verdicts = [] {
      nlohmann::json v = nlohmann::json::object();
      for (const std::string& name : kVerdicts) v[name] = 0;
      return v;
    };
    nlohmann::json verdicts = no_verdicts();
    std::vector<nlohmann::json> verdicts_of(plugins.size(), no_verdicts());
    std::vector<long> ok(plugins.size()), done(plugins.size());
    std::vector<std::vector<double>> settle(plugins.size());
    for (const auto& [i, r] : rows) {
      counts[r.status] = counts.value(r.status, 0) + 1;
      verdicts[r.verdict] = verdicts.value(r.verdict, 0) + 1;
      verdicts_of[r.controller][r.verdict] = verdicts_of[r.controller].value(r.verdict, 0) + 1;
      ++done[r.controller];
      ok[r.controller] += r.success;
      if (r.settle_time >= 0) settle[r.controller].push_back(r.settle_time);
    }
    j["counts"] = counts;
    j["verdicts"] = verdicts;
    nlohmann::json per = nlohmann::json::object();
    for (size_t c = 0; c < plugins.size(); ++c) {
      nlohmann::json pc;
      pc["done"] = done[c];
      pc["successes"] = ok[c];
      pc["success_rate"] = done[c] ? static_cast<double>(ok[c]) / done[c] : 0.0;
      pc["verdicts"] = verdicts_of[c];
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
    // Until the results are in place the journal stays, and a failure keeps the staging folder with
    // it: --resume then takes every journaled flight from there.
    const auto keep_journal = [&](const std::string& why) {
      folder->keep_staging();
      std::fprintf(stderr,
                   "%s%s; nothing was put in place, '%s' is as before. The %ld finished flights journaled so "
                   "far are kept in '%s/%s': make room, then run the same command with --resume to finish\n",
                   kWho, why.c_str(), shown.c_str(), journaled, folder->staging().c_str(), kJournal);
      return false;
    };
    try {
      RowFile csv((folder->staging() + "/results.csv"), header);
      for (const auto& [i, r] : rows) csv.write_row(r.text.data(), r.text.size());
    } catch (const OutputError& e) {
      return keep_journal(folder->display(e.what()));
    }
    // The maps, from the results.csv just written; only for a whole sweep.
    if (status == "completed") {
      std::vector<std::string> names;
      for (const auto& p : plugins) names.push_back(p->name());
      const PlotResult p = write_sweep_plots(sweep, names, folder->staging());
      if (!p.error.empty()) return keep_journal(folder->display(p.error));
      for (const auto& w : p.warnings) warnings.push_back(folder->display(w));
      if (p.stop_signal) {
        plot_signal = p.stop_signal;
        warnings.push_back(stop_message(p.stop_signal, "while plotting; the plots are incomplete"));
      }
      for (const auto& f : sweep_plot_files(sweep, names))
        if (fs::exists(fs::path(folder->staging()) / f)) plots_written.push_back(f);
    }
    j["plots"] = plots_written;
    for (const std::string& w : plugin_faults) warnings.push_back(w);
    j["warnings"] = warnings;
    try {
      sweep_json->write(j);
      for (const auto& w : folder->commit()) std::fprintf(stderr, "%swarning: %s\n", kWho, w.c_str());
    } catch (const OutputError& e) {
      return keep_journal(e.what());
    }
    // The results are in place: the journal (moved in with them, and listed in their manifest, so a
    // later run removes it if this one dies now) and the stale staging folders can go.
    journal.reset();
    std::error_code journal_ec;
    fs::remove(folder->target() + "/" + kJournal, journal_ec);
    folder->drop_stale();  // Their rows are in the results now (with --resume), or replaced.
    for (const auto& w : warnings) std::fprintf(stderr, "%swarning: %s\n", kWho, w.c_str());
    if (args.keep == "failures" && failures > static_cast<long>(kMaxKeptFailures))
      std::fprintf(
          stderr,
          "%sflights/ keeps the %zu failing flights of lowest index of %ld (--keep all keeps every one)\n",
          kWho, kMaxKeptFailures, failures);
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
  DoneNote note;                  // A supervised child's word to its parent (see supervise below).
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
    if (!signal && note.fd >= 0 && ended_the_process(so_far.message)) {
      // A supervised child (see supervise below), in the fault handler's last words: the row is
      // journaled already; say so, to the user and to the parent, which flies the flights left.
      const std::string message = "flight " + std::to_string(rec.index) + ": controller '" +
                                  plugins[rec.controller]->name() + "' " + so_far.message +
                                  "; recorded as controller_error";
      const std::string line = kWho + message + ", the flights left are flown on\n";
      if (::write(STDERR_FILENO, line.data(), line.size()) < 0) {
      }
      note.fault(message);
      ::_exit(kPluginFaultExit);
    }
    {
      std::lock_guard<std::mutex> lock(mutex);
      std::string message = "flight " + std::to_string(rec.index) + ": ";
      if (signal) {
        message += so_far.message;
      } else if (ended_the_process(so_far.message)) {
        record(rec, &f, &so_far);
        message += "controller '" + plugins[rec.controller]->name() + "' " + so_far.message +
                   "; recorded as controller_error and the sweep stops here: --resume flies the remaining "
                   "flights";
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
  // A plugin that ends the process: its flight's row goes into the journal first (a dup of the
  // journal's descriptor, so it stays valid even if the journal is closed after an error).
  const int fault_fd = root && journal ? ::dup(journal->fd()) : -1;
  opts.fault_fd = fault_fd;
  opts.fault_row = [&](const FlightRecord& rec) { return make_row(rec).text; };
  // Supervised: the flights fly in a child process that this one watches (forked here, where no
  // other thread runs; not under MPI). A plugin that ends the child (exit, abort, a fatal signal) has
  // its flight journaled as controller_error by the fault handler; the child is then started again
  // for the flights left, so one command finishes the sweep whatever a plugin does. A child that
  // died without saying why (SIGKILL, _exit) is started again flying one flight at a time; then the
  // first flight it had not finished is the one that ended it, and it is recorded as such. Worker
  // processes per flight would cost a fork per flight; this costs one per plugin crash.
  // The supervisor's side: every row a dead child journaled; how many were new.
  const auto take_journaled = [&] {
    const size_t before = rows.size();
    std::ifstream jin(journal ? journal->path() : std::string());
    std::string line;
    for (int k = 0; k < 2 && std::getline(jin, line);) ++k;  // The fingerprint and the header.
    while (std::getline(jin, line) && !jin.eof())
      if (std::optional<Row> r = parse_row(line, sweep, row_names); r && !rows.count(row_index(line))) {
        failures += r->failure();
        ++finished;
        ++journaled;
        rows[row_index(line)] = std::move(*r);
      }
    return rows.size() - before;
  };
  // A child flying one flight at a time, in todo's order, died without a word: the first flight it
  // did not finish ended it. Records that flight as controller_error; false when there is none.
  const auto blame_first_unfinished = [&](const ChildEnd& end) {
    const auto it = std::find_if(todo.begin(), todo.end(), [&](long i) { return !rows.count(i); });
    if (it == todo.end()) return false;
    FlightRecord rec;
    rec.index = *it;
    rec.controller = static_cast<int>(*it / sweep.points());
    rec.values = sweep.values(*it % sweep.points());
    rec.status = to_string(Outcome::kControllerError);
    rec.verdict = flight_verdict(rec.status, rec.metrics, sweep.success);
    Row row = make_row(rec);
    const std::string why = "flight " + std::to_string(*it) + ": controller '" +
                            plugins[rec.controller]->name() + "' ended the process while flying it (" +
                            end.how() +
                            "; a plugin's _exit() or SIGKILL cannot be caught, so t is not known); recorded "
                            "as controller_error, the flights left are flown on";
    std::fprintf(stderr, "%s%s\n", kWho, why.c_str());
    plugin_faults.push_back(why);
    try {
      if (journal) journal->write_row(row.text.data(), row.text.size());
      ++journaled;
    } catch (const OutputError&) {
    }
    failures += row.failure();
    ++finished;
    rows[*it] = std::move(row);
    return true;
  };
  const auto supervise = [&] {
    for (;;) {
      ChildEnd end;
      if (fork_watched(&note, &end)) return;  // The child (or no child could be made): fly here.
      if (end.done) {
        folder->keep_staging();  // The child put the results in place, or kept its journal.
        std::_Exit(end.code);
      }
      const bool explained = take_journaled() > 0 && !end.said.empty();
      if (!end.said.empty()) plugin_faults.push_back(end.said);
      if (!explained && opts.jobs > 1) {
        opts.jobs = 1;
        std::fprintf(stderr,
                     "%sthe flights' process ended (%s) without saying why; flying the rest one at a time "
                     "to find the flight that ended it\n",
                     kWho, end.how().c_str());
      } else if (!explained && !blame_first_unfinished(end)) {
        // It died outside any flight: say so and keep the journal rather than try for ever.
        std::fprintf(stderr,
                     "%sthe flights' process ended (%s) after its last flight; the %ld finished flights are "
                     "kept in '%s/%s': run the same command with --resume to finish\n",
                     kWho, end.how().c_str(), journaled, folder->staging().c_str(), kJournal);
        folder->keep_staging();
        std::_Exit(kExitRunFailed);
      }
      todo.clear();
      for (long i = 0; i < sweep.flights(); ++i)
        if (!rows.count(i)) todo.push_back(i);
    }
  };
  if (!cluster.mpi()) supervise();  // Not once MPI is initialized: forking an MPI process is not safe.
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
            if (std::optional<Row> r = parse_row(line, sweep, row_names))
              add_row(row_index(line), std::move(*r));
        } else if (tag == kFileTag) {
          const size_t a = bytes.find('\n'), b = bytes.find('\n', a + 1);
          const std::string index = bytes.substr(0, a), file = bytes.substr(a + 1, b - a - 1);
          const fs::path dir = fs::path(folder->staging()) / "flights" / index;
          if (!make_room(std::atol(index.c_str()), dir.parent_path())) continue;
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
    note.send();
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
  if (!plugin_faults.empty()) return kExitRunFailed;  // Every row is there; a plugin ended the process.
  return plot_signal ? 128 + plot_signal : kExitOk;
}

}  // namespace hummingbird
