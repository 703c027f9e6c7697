// Rank 0's output folder of a sweep: opening it (locked, checked, a staging folder with sweep.json
// reserved and the journal begun), --resume's rows (the previous results.csv and the journals of
// killed runs, each refused when it was flown with other input), and the end: results.csv, the maps,
// sweep.json and the folder put in place. Until then the journal holds every finished row, so a sweep
// killed outright (or one whose end fails) leaves them for --resume.
#include <algorithm>
#include <fstream>

#include "figures/sweep_plots.h"
#include "flight/stop.h"
#include "scene/scene_overrides.h"
#include "sweep/job.h"

namespace hummingbird {
namespace fs = std::filesystem;
namespace {

// Copies <from>/flights/<index>/ into the staging folder; whether a whole record is there now.
bool take_kept(SweepJob& job, const std::string& from, long index) {
  std::error_code ec;
  const fs::path src = fs::path(from) / "flights" / std::to_string(index);
  if (!fs::is_regular_file(src / "state.csv", ec) || !fs::is_regular_file(src / "summary.json", ec))
    return false;
  const fs::path dst = fs::path(job.folder->staging()) / "flights" / std::to_string(index);
  fs::create_directories(dst.parent_path(), ec);
  fs::copy(src, dst, fs::copy_options::recursive, ec);
  if (!ec) return true;
  fs::remove_all(dst, ec);
  return false;
}

std::string joined(const std::vector<std::string>& phrases) {
  std::string s;
  for (const std::string& p : phrases) s += (s.empty() ? "" : "; ") + p;
  return s;
}

// --resume continues only a run of the same input bytes and program (what its sweep.json or journal
// recorded at its start): throws OutputError with the refusal. Numeric differences are warnings.
void check_continuable(SweepJob& job, const nlohmann::json& recorded, const std::string& source) {
  const std::string start = "--resume: '" + job.shown +
                            "' was started with other input (another sweep, scene, "
                            "plugin or program version): ";
  const std::string end = "; run without --resume to replace its results";
  if (!recorded.is_object() || !recorded.contains("version"))
    throw OutputError(start + source + " records no provenance (written by an older hummingbird)" + end);
  const ProvenanceDiff d =
      compare_provenance(provenance_from_json(recorded), job.provenance, "when the run started", "now");
  for (const std::string& w : d.warnings) {
    const std::string warning = "--resume: the flights already done (" + source +
                                ") were flown with another numeric environment: " + w;
    if (std::find(job.warnings.begin(), job.warnings.end(), warning) == job.warnings.end())
      job.warnings.push_back(warning);
  }
  if (!d.refused.empty()) throw OutputError(start + joined(d.refused) + " (as " + source + " records)" + end);
}

// The finished rows of the previous results.csv in this (our) folder; returns the invalid ones.
long take_previous_results(SweepJob& job) {
  std::ifstream in(job.folder->target() + "/results.csv");
  if (!in) return 0;
  nlohmann::json recorded;
  try {
    std::ifstream js(job.folder->target() + "/sweep.json");
    recorded = nlohmann::json::parse(js).value("provenance", nlohmann::json());
  } catch (const std::exception&) {
  }
  check_continuable(job, recorded, job.shown + "/sweep.json");
  std::string line;
  std::getline(in, line);
  if (line + "\n" != job.header)
    throw OutputError("--resume: '" + job.shown +
                      "' holds the results of another sweep (or of this sweep file before it was edited, or "
                      "of another base scene); run without --resume to replace them");
  long invalid = 0;
  while (std::getline(in, line)) {
    if (in.eof()) break;  // A last line without '\n' is not a whole row.
    const std::optional<Row> r = parse_row(line, job.sweep, job.row_names);
    if (!r) {
      ++invalid;
      continue;
    }
    const long index = row_index(line);
    // With --keep all, a flights/<index>/ the user removed is made again by flying it again, except
    // for a controller_error (flying a plugin that ended the process would end it again). --keep
    // failures keeps at most 100 of them, so a missing folder is not a loss.
    if (!take_kept(job, job.folder->target(), index) && job.req.keep == "all" &&
        r->status != "controller_error")
      continue;
    job.rows[index] = *r;
  }
  return invalid;
}

// The rows of one killed run's journal (SIGKILL, a dead machine, a full disk at the end), with their
// kept flights/<index>/; returns the invalid ones.
long take_journal(SweepJob& job, const std::string& stale) {
  std::ifstream jin(stale + "/" + kJournal);
  std::string first, second, line;
  if (!std::getline(jin, first)) return 0;  // Killed before its journal began: nothing to take.
  nlohmann::json recorded;
  try {
    if (first.rfind("# ", 0) == 0) recorded = nlohmann::json::parse(first.substr(2));
  } catch (const std::exception&) {
  }
  check_continuable(job, recorded, "the journal of a killed run, " + stale + "/" + kJournal);
  if (!std::getline(jin, second) || second + "\n" != job.header) return 0;
  long invalid = 0;
  while (std::getline(jin, line)) {
    if (jin.eof()) break;  // Cut by the kill.
    std::optional<Row> r = parse_row(line, job.sweep, job.row_names);
    if (!r) {
      ++invalid;
      continue;
    }
    const long index = row_index(line);
    if (job.rows.count(index)) continue;
    std::error_code ec;
    const fs::path kept = fs::path(stale) / "flights" / std::to_string(index);
    // Killed while writing it (or it cannot be copied): fly it again. Killed after the row and before
    // its folder came (another rank's flight files follow its row): with --keep all, fly it again too,
    // as for a folder missing from the previous results.
    if (fs::exists(kept, ec) ? !take_kept(job, stale, index)
                             : job.req.keep == "all" && r->status != "controller_error")
      continue;
    job.rows[index] = std::move(*r);
  }
  return invalid;
}

// The folder, sweep.json reserved, the journal begun, --resume's rows and the flights left.
void open_folder(SweepJob& job) {
  const SweepRequest& req = job.req;
  job.folder = std::make_unique<OutputFolder>(
      req.out.empty() ? "output/" + job.sweep.name : req.out, "sweep", req.force,
      std::vector<std::string>{"results.csv", "sweep.json", "flights/", "plots/"}, 64, /*keep_stale=*/true);
  job.sweep_json = std::make_unique<ReservedFile>(job.folder->staging(), "sweep.json");
  job.journal = std::make_unique<RowFile>(job.folder->staging() + "/" + kJournal,
                                          "# " + json_line(to_json(job.provenance)) + "\n" + job.header);
  job.shown = job.folder->shown();
  if (req.resume) {
    long invalid = take_previous_results(job);
    for (const std::string& stale : job.folder->stale()) invalid += take_journal(job, stale);
    if (invalid)
      job.warn("--resume: " + std::to_string(invalid) +
               " rows of the previous results or journals are not rows this sweep writes (a wrong index, "
               "value, status or number); their flights are flown again");
    job.resumed = static_cast<long>(job.rows.size());
  }
  for (const auto& [i, r] : job.rows)
    if (job.journal) {
      try {
        job.journal->write_row(r.text.data(), r.text.size());
        ++job.journaled;
      } catch (const OutputError&) {
        job.journal.reset();
      }
    }
}

}  // namespace

std::optional<SweepReport> open_output(SweepJob& job) {
  job.header = results_header(job.sweep);
  int code = 0;
  std::string problem;
  std::exception_ptr error;
  if (job.root) {
    try {
      open_folder(job);
    } catch (const OutputError& e) {
      problem = e.what();
      error = std::current_exception();
      code = kSweepBadInput;
    } catch (const StopRequested& e) {
      problem = stop_message(
          e.signal, "while examining the output folder, before the first flight; nothing was written");
      code = 128 + e.signal;
    }
  }
  if (auto stop = agreed(job, code, problem, error)) return stop;
  for (long i = 0; job.root && i < job.sweep.flights(); ++i)
    if (!job.rows.count(i)) job.todo.push_back(i);
  return std::nullopt;
}

bool make_room(SweepJob& job, long index, const fs::path& flights) {
  if (job.req.keep != "failures") return true;
  long evict = -1;
  const bool in = job.kept.admit(index, &evict);
  std::error_code ec;
  if (evict >= 0) fs::remove_all(flights / std::to_string(evict), ec);
  return in;
}

void salvage_kept(SweepJob& job) {
  const fs::path flights = fs::path(job.folder->staging()) / "flights";
  std::vector<long> salvaged;
  std::error_code ec;
  for (fs::directory_iterator it(flights, ec), end; !ec && it != end; it.increment(ec))
    salvaged.push_back(std::atol(it->path().filename().c_str()));
  std::sort(salvaged.begin(), salvaged.end());
  for (long i : salvaged)
    if (!make_room(job, i, flights)) fs::remove_all(flights / std::to_string(i), ec);
  if (job.req.announce_size) {
    const std::string note = kept_size_note(job.sweep, job.req.keep, job.shown);
    if (!note.empty()) job.say(note);
  }
}

namespace {

std::vector<std::string> controller_names(const SweepJob& job) {
  std::vector<std::string> names;
  for (const auto& p : job.plugins) names.push_back(p->name());
  return names;
}

// sweep.json, but for its plots and warnings.
nlohmann::json sweep_summary(SweepJob& job, const std::string& status, const std::string& message,
                             double wall) {
  nlohmann::json j;
  j["version"] = version();
  j["sweep"] = resolved_sweep(job.sweep, job.plugins);
  j["fingerprint"] = fingerprint(job.sweep);
  j["overrides"] = overrides_json(job.sweep.overrides);
  j["provenance"] = to_json(job.provenance);
  j["status"] = status;
  if (!message.empty()) j["message"] = message;
  j["flights"] = job.sweep.flights();
  j["done"] = job.rows.size();
  j["resumed"] = job.resumed;
  j["flown"] = job.finished;
  std::vector<const Row*> rows;
  for (const auto& [i, r] : job.rows) rows.push_back(&r);
  add_tallies(j, rows, controller_names(job));
  j["wall_time_s"] = wall;
  j["flights_per_second"] = wall > 0 ? job.finished / wall : 0.0;
  j["jobs"] = job.jobs;
  j["ranks"] = job.ranks;
  if (job.cluster.distributed()) j["mpi"] = Cluster::library();
  return j;
}

// Until the results are in place the journal stays, and a failure keeps the staging folder with it:
// --resume then takes every journaled flight from there.
bool keep_journal(SweepJob& job, const std::string& why) {
  job.folder->keep_staging();
  job.say(why + "; nothing was put in place, '" + job.shown + "' is as before. The " +
          std::to_string(job.journaled) + " finished flights journaled so far are kept in '" +
          job.folder->staging() + "/" + kJournal +
          "': make room, then run the same command with --resume to finish");
  return false;
}

// The gnuplots the maps are drawn with: one per flight thread of every rank (all of them idle by
// then), at most the cores and the pictures (sweep_plot_processes).
int map_processes(const SweepJob& job) {
  return sweep_plot_processes(job.sweep, controller_names(job), job.jobs * std::max(1, job.ranks));
}

// The maps, from the results.csv just written (only for a whole sweep); an error, or "".
std::string write_maps(SweepJob& job) {
  const std::vector<std::string> names = controller_names(job);
  const PlotResult p =
      write_sweep_plots(job.sweep, names, job.folder->staging(), map_processes(job), &job.map_gnuplots);
  job.map_gnuplots.clear();  // Any left unfed end now.
  if (!p.error.empty()) return job.folder->display(p.error);
  for (const auto& w : p.warnings) job.warnings.push_back(job.folder->display(w));
  if (p.stop_signal) {
    job.plot_signal = p.stop_signal;
    job.warnings.push_back(stop_message(p.stop_signal, "while plotting; the plots are incomplete"));
  }
  for (const auto& f : sweep_plot_files(job.sweep, names))
    if (fs::exists(fs::path(job.folder->staging()) / f)) job.plots_written.push_back(f);
  return "";
}

}  // namespace

void start_map_gnuplots(SweepJob& job) {
  if (sweep_plot_files(job.sweep, controller_names(job)).empty()) return;
  const int n = map_processes(job);
  job.map_gnuplots.reserve(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) job.map_gnuplots.emplace_back(job.folder->staging());
}

bool finish(SweepJob& job, const std::string& status, const std::string& message) {
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - job.start).count();
  job.wall = wall;
  nlohmann::json j = sweep_summary(job, status, message, wall);
  try {
    RowFile csv((job.folder->staging() + "/results.csv"), job.header);
    for (const auto& [i, r] : job.rows) csv.write_row(r.text.data(), r.text.size());
  } catch (const OutputError& e) {
    return keep_journal(job, job.folder->display(e.what()));
  }
  if (status == "completed")
    if (const std::string error = write_maps(job); !error.empty()) return keep_journal(job, error);
  j["plots"] = job.plots_written;
  for (const std::string& w : job.plugin_faults) job.warnings.push_back(w);
  j["warnings"] = job.warnings;
  try {
    job.sweep_json->write(j);
    for (const auto& w : job.folder->commit()) job.warn(w);
  } catch (const OutputError& e) {
    return keep_journal(job, e.what());
  }
  // The results are in place: the journal (moved in with them, and listed in their manifest, so a
  // later run removes it if this one dies now) and the stale staging folders can go.
  job.journal.reset();
  std::error_code journal_ec;
  fs::remove(job.folder->target() + "/" + kJournal, journal_ec);
  job.folder->drop_stale();  // Their rows are in the results now (with --resume), or replaced.
  for (const auto& w : job.warnings) job.warn(w);
  return true;
}

}  // namespace hummingbird
