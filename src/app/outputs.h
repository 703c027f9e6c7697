// What a run leaves in its output folder: state.csv (one row per control sample, flushed as written)
// and summary.json (the resolved scene and the result, written to a temporary file and renamed).
// prepare_output_dir() clears a previous run's files so no stale result can be mistaken for this one.
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "app/runner.h"

namespace hummingbird {

// The output folder cannot be created or written: bad input, exit 2.
struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Creates dir, removes the files and folders a previous run or compare left, checks it is writable.
void prepare_output_dir(const std::string& dir);

// The CSV header's fixed start (further columns follow).
extern const char* const kStateCsvColumns;

class CsvWriter : public RunObserver {
 public:
  explicit CsvWriter(const std::string& path);  // Throws OutputError.
  ~CsvWriter() override;
  void on_sample(const Sample& s) override;

 private:
  int fd_ = -1;
  std::string path_;
};

nlohmann::json vehicle_json(const Vehicle& v);
nlohmann::json scene_json(const Scene& scene);  // Everything, defaults filled in.
nlohmann::json summary_json(const Scene& scene, const std::string& controller, const RunResult& r);

// Writes path.tmp, then renames it to path, so a reader never sees half a file.
void write_json_atomic(const std::string& path, const nlohmann::json& j);

// Shortest text that reads back to the same double.
std::string format_double(double x);

}  // namespace hummingbird
