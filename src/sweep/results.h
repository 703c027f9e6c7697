// The sweep's result files, row by row: a row of results.csv built from a flight's record, read back
// and checked (for --resume, a journal, another rank), the kept-failures cap of flights/ and one
// flight's flights/<index>/ record. Here, not in output/, because every one of them knows the sweep's
// columns; output/ gives the files they are written with (RowFile, ReservedFile, CsvWriter).
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "host/plugin_host.h"
#include "sweep/flight_tape.h"
#include "sweep/runner.h"
#include "sweep/sweep.h"

namespace hummingbird {

constexpr const char* kJournal = "journal.csv";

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

// results.csv's header line (ends in '\n').
std::string results_header(const Sweep& sweep);
// A controller's name as results.csv gives it (',', '"' and control characters become '_').
std::string csv_safe(std::string s);
// The row of a finished flight; name: its controller's csv_safe name; tracks: the sweep's (the
// tracking_rms column).
Row make_row(const FlightRecord& rec, const std::string& name, bool tracks);
// A whole results.csv row (without its '\n') read back. A row that is not one this sweep could have
// written for its index, or holds a control character, is none. names: the csv_safe names.
std::optional<Row> parse_row(const std::string& line, const Sweep& sweep,
                             const std::vector<std::string>& names);
long row_index(const std::string& text);

// FNV-1a over the sweep file and the base scene, as sweep.json's "fingerprint".
std::string fingerprint(const Sweep& s);
// One line of JSON (a journal's first line, a message between ranks).
std::string json_line(const nlohmann::json& j);

// --keep failures keeps flights/<index>/ for this many failing flights at most: those of lowest
// index, whatever order they finish in, so flights/ is the same for any --jobs, ranks and --resume.
constexpr size_t kMaxKeptFailures = 100;

// The failing flights that have a folder: admit() says whether flight `index` gets one (again true
// for the same index, for its second file from another rank) and, when a kept one of higher index
// must go to make room, sets *evict to it (else -1). A flight refused or evicted is never admitted.
class KeptFailures {
 public:
  bool admit(long index, long* evict);

 private:
  std::set<long> kept_, dropped_;
};

// flights/<index>/ of one flight: its state.csv and summary.json, whole or not at all, from the
// flight's tape (null: from r.trajectory, which is empty for a flight that never flew). Throws
// OutputError.
void write_flight_record(const std::filesystem::path& dir, const FlightScenes& f,
                         const std::string& controller, const RunResult& r, const nlohmann::json& provenance,
                         FlightTape* tape);
// A file's bytes; throws OutputError.
std::string read_whole(const std::filesystem::path& path);

// Before the flights: how much flights/ may take, as a note ("" for --keep none).
std::string kept_size_note(const Sweep& sweep, const std::string& keep, const std::string& shown);

// sweep.json's "sweep": the sweep as resolved (controllers by name and path, axes, plant).
nlohmann::json resolved_sweep(const Sweep& s, const std::vector<std::unique_ptr<ControllerPlugin>>& plugins);
// sweep.json's "counts", "verdicts" and "controllers" of the rows.
void add_tallies(nlohmann::json& j, const std::vector<const Row*>& rows,
                 const std::vector<std::string>& names);

}  // namespace hummingbird
