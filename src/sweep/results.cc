// The rows of results.csv (built, read back, checked), the kept-failures cap, flights/<index>/ and
// the parts of sweep.json that are the rows' tallies.
#include "sweep/results.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "figures/sweep_plots.h"
#include "output/writers.h"

namespace hummingbird {
namespace fs = std::filesystem;

std::string fingerprint(const Sweep& s) {
  // FNV-1a over the sweep file, the base scene and, when there are any, the --set overrides.
  uint64_t h = 1469598103934665603ULL;
  const auto add = [&h](const std::string& text) {
    for (unsigned char c : text) h = (h ^ c) * 1099511628211ULL;
    h = (h ^ 0xff) * 1099511628211ULL;
  };
  add(s.text);
  add(s.scene_text);
  for (const SceneOverride& o : s.overrides) add("--set " + o.key + "=" + o.value);
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

namespace {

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

}  // namespace

std::optional<Row> parse_row(const std::string& line, const Sweep& sweep,
                             const std::vector<std::string>& names) {
  const size_t status_col = 2 + sweep.axes.size();
  if (std::any_of(line.begin(), line.end(),
                  [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }))
    return std::nullopt;
  const auto f = split_csv_row(line);
  if (f.size() != status_col + (sweep.tracks ? 11 : 10) || !whole_number(f[0]) || (f[0].size() > 1 && f[0][0] == '0'))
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

// flights/<index>/ of one flight: its state.csv and summary.json, whole or not at all.
void write_flight_record(const fs::path& dir, const FlightScenes& f, const std::string& controller,
                         const RunResult& r, const nlohmann::json& provenance, FlightTape* tape) {
  std::error_code ec;
  fs::create_directory(dir, ec);
  if (ec) throw OutputError("cannot create '" + dir.string() + "': " + ec.message());
  const std::string csv_path = dir.string() + "/state.csv";
  if (tape) {
    tape->write_csv(csv_path);
  } else {
    CsvWriter csv(csv_path, false, f.plant.reference.moving());
    for (const Sample& s : r.trajectory) csv.on_sample(s);
  }
  ReservedFile summary(dir.string(), "summary.json");
  nlohmann::json j = tape ? summary_json(f.plant, controller, r, tape->report(r))
                          : summary_json(f.plant, controller, r);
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

bool KeptFailures::admit(long index, long* evict) {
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

namespace {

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

}  // namespace

// Before the flights: how much flights/ may take (each kept flight's state.csv, from the base
// scene's samples), for a sweep that would otherwise fill a disk unannounced.
std::string kept_size_note(const Sweep& sweep, const std::string& keep, const std::string& shown) {
  if (keep == "none") return "";
  const long rows = sweep.base.simulation.samples();
  const double flight_mb = rows * kStateRowBytes / 1e6;
  const long n = keep == "all" ? sweep.flights() : std::min<long>(sweep.flights(), kMaxKeptFailures);
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%ld flights of about %ld samples; %s/flights/ keeps %s %ld (%s each, up to %s)",
                sweep.flights(), rows, shown.c_str(),
                keep == "all" ? "every flight:" : "the failing flights of lowest index, at most", n,
                size_text(flight_mb).c_str(), size_text(n * flight_mb).c_str());
  return buf;
}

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

// One line of JSON (a journal's first line, a message between ranks).
std::string json_line(const nlohmann::json& j) {
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

Row make_row(const FlightRecord& rec, const std::string& name, bool tracks) {
  Row row;
  row.controller = rec.controller;
  row.status = rec.status;
  row.verdict = rec.verdict;
  row.success = rec.flown && rec.metrics.success;
  row.settle_time = rec.flown ? rec.metrics.settle_time : -1;
  std::string t = std::to_string(rec.index) + "," + name;
  for (double v : rec.values) t += "," + format_double(v);
  t += "," + rec.status + "," + rec.verdict + "," + (row.success ? "1" : "0");
  if (rec.flown) {
    const FlightMetrics& m = rec.metrics;
    t += "," + (m.settle_time >= 0 ? format_double(m.settle_time) : std::string());
    for (double x :
         {m.final_position_error, m.final_angle_error, m.max_tilt, m.peak_sigma, m.saturation_fraction})
      t += "," + format_double(x);
    if (tracks) t += "," + format_double(m.tracking_rms);
    t += "," + std::to_string(m.integrator_steps);
  } else {
    t += tracks ? ",,,,,,,," : ",,,,,,,";
  }
  row.text = t + "\n";
  return row;
}

long row_index(const std::string& text) { return std::strtol(text.c_str(), nullptr, 10); }

std::string results_header(const Sweep& sweep) {
  std::string header = "index,controller";
  for (const auto& a : sweep.axes) header += "," + a.key;
  return header +
         ",status,verdict,success,settle_time,final_position_error,final_angle_error,max_tilt,peak_sigma,"
         "saturation_fraction," +
         (sweep.tracks ? "tracking_rms," : "") + "integrator_steps\n";
}

namespace {

nlohmann::json no_verdicts() {
  nlohmann::json v = nlohmann::json::object();
  for (const std::string& name : kVerdicts) v[name] = 0;
  return v;
}

// One controller's entry of sweep.json's "controllers".
nlohmann::json controller_tally(long done, long ok, const nlohmann::json& verdicts, std::vector<double> st) {
  nlohmann::json pc;
  pc["done"] = done;
  pc["successes"] = ok;
  pc["success_rate"] = done ? static_cast<double>(ok) / done : 0.0;
  pc["verdicts"] = verdicts;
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
  return pc;
}

}  // namespace

void add_tallies(nlohmann::json& j, const std::vector<const Row*>& rows,
                 const std::vector<std::string>& names) {
  nlohmann::json counts = nlohmann::json::object();
  nlohmann::json verdicts = no_verdicts();
  std::vector<nlohmann::json> verdicts_of(names.size(), no_verdicts());
  std::vector<long> ok(names.size()), done(names.size());
  std::vector<std::vector<double>> settle(names.size());
  for (const Row* r : rows) {
    counts[r->status] = counts.value(r->status, 0) + 1;
    verdicts[r->verdict] = verdicts.value(r->verdict, 0) + 1;
    verdicts_of[r->controller][r->verdict] = verdicts_of[r->controller].value(r->verdict, 0) + 1;
    ++done[r->controller];
    ok[r->controller] += r->success;
    if (r->settle_time >= 0) settle[r->controller].push_back(r->settle_time);
  }
  j["counts"] = counts;
  j["verdicts"] = verdicts;
  nlohmann::json per = nlohmann::json::object();
  for (size_t c = 0; c < names.size(); ++c)
    per[names[c]] = controller_tally(done[c], ok[c], verdicts_of[c], settle[c]);
  j["controllers"] = per;
}

}  // namespace hummingbird
