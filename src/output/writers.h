// What a run leaves in its output folder: state.csv (one row per control sample, flushed as written)
// and summary.json (the resolved scene and the result). Every write is checked: a CSV row is written
// whole or not at all (a short write on a full disk is cut back), and the summary's space is
// reserved before the flight so it can be written when the disk has filled up during the run.
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "flight/flight.h"
#include "flight/target.h"

namespace hummingbird {

// The output folder cannot be created or written (exit 2 before the flight, exit 1 during it).
struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The program's version, as every summary.json and compare.json records it.
const char* version();

// The CSV header's fixed start (further columns follow).
extern const char* const kStateCsvColumns;

// A CSV file written a row at a time with one write(2) each: a row is in the file whole or not at
// all. A failed or short write (a full disk) is cut back to the last whole row and throws
// OutputError naming the file and the error.
class RowFile {
 public:
  RowFile(const std::string& path, const std::string& header);  // Throws OutputError.
  ~RowFile();
  RowFile(const RowFile&) = delete;
  RowFile& operator=(const RowFile&) = delete;
  void write_row(const char* data, size_t size);  // data ends with '\n'.
  const std::string& path() const { return path_; }
  int fd() const { return fd_; }  // -1 after an error closed it.

 private:
  int fd_ = -1;
  off_t size_ = 0;  // Bytes of whole rows written.
  std::string path_;
};

// state.csv: one row per control sample. With motor_lag, sigma1..4 are the achieved spin rates at t
// and four more columns, sigma_cmd1..4, hold the command. With a moving reference, the last columns
// are the reference at t: o_des1..3, v_des1..3, yaw_des.
class CsvWriter : public RunObserver {
 public:
  // Throws OutputError.
  explicit CsvWriter(const std::string& path, bool motor_lag = false, bool reference = false);
  // The columns of a scene's state.csv.
  static CsvWriter for_scene(const std::string& path, const Scene& scene);
  void on_sample(const Sample& s) override;

 private:
  RowFile file_;
  bool motor_lag_, reference_;
};

// measured.csv: t and the state the controller was handed at t (o1..w3), one row per sample.
class MeasuredCsvWriter : public RunObserver {
 public:
  explicit MeasuredCsvWriter(const std::string& path);  // Throws OutputError.
  void on_sample(const Sample& s) override;

 private:
  RowFile file_;
};

// A result file whose space is taken on the disk before the work starts: the constructor allocates
// `bytes` in a hidden file (.NAME.reserved) in dir, write() fills it, cuts it to size and renames it
// to NAME. Without write() the destructor removes it, so no temporary file is left.
class ReservedFile {
 public:
  static constexpr size_t kMinBytes = 256 * 1024;
  ReservedFile(const std::string& dir, const std::string& name, size_t bytes = kMinBytes);  // OutputError.
  ~ReservedFile();
  ReservedFile(const ReservedFile&) = delete;
  ReservedFile& operator=(const ReservedFile&) = delete;
  void write(const std::string& text);  // Throws OutputError; at most once.
  void write(const nlohmann::json& j) { write(dump_json(j)); }
  const std::string& path() const { return path_; }

  // JSON text as every result file has it: indented, and any text that is not UTF-8 (a file name,
  // a plugin's message) kept with U+FFFD in place of the bad bytes instead of failing.
  static std::string dump_json(const nlohmann::json& j);

 private:
  std::string tmp_, path_;
  int fd_ = -1;
};

nlohmann::json vehicle_json(const Vehicle& v);
nlohmann::json scene_json(const Scene& scene);  // Everything, defaults filled in.
// summary.json: the scene, r's outcome and counts, and what the samples gave (samples, final_state,
// peak_sigma, the target and tracking blocks) as a SamplesTracker took them during the flight. The
// target block judges the flight's own outcome, so a later stage (rendering, plotting) that changes
// r's outcome does not undo it.
nlohmann::json summary_json(const Scene& scene, const std::string& controller, const RunResult& r,
                            const SamplesReport& samples);
// The same for a flight that kept its trajectory (or flew no sample): samples_report(scene, r).
nlohmann::json summary_json(const Scene& scene, const std::string& controller, const RunResult& r);
// summary.json's target block: o, yaw, reached, settle_time, final_position_error,
// final_attitude_error (null when unknown).
nlohmann::json target_json(const TargetReport& t);
// summary.json's tracking block: {whole, second_half} each {rms_position_error, max_position_error,
// rms_yaw_error} (null without samples).
nlohmann::json tracking_json(const TrackingReport& t);

// Shortest text that reads back to the same double.
std::string format_double(double x);

}  // namespace hummingbird
