// A sweep flight's samples taped while it flies, for its flights/<index>/ record should the flight be
// kept, which is known only at its end (--keep failures). What state.csv shows of each sample (t, x,
// u, sigma, ubar and, with a moving reference, o_des, v_des, yaw_des) goes in binary to a hidden,
// already unlinked file in the output folder (or a rank's scratch folder), 64 KiB at a time, and
// summary.json's figures into a SamplesTracker: memory stays flat in the flight's length, and the
// file is gone with the tape. Only a kept flight turns its tape into state.csv, the same bytes
// CsvWriter writes from the samples themselves.
#pragma once

#include <string>
#include <vector>

#include "flight/target.h"
#include "scene/scene.h"

namespace hummingbird {

class FlightTape : public RunObserver {
 public:
  // dir: where the hidden file is made. A tape that cannot be made or written does not stop the
  // flight: write_csv() reports it.
  FlightTape(const std::string& dir, const Scene& plant);
  ~FlightTape() override;
  FlightTape(const FlightTape&) = delete;
  FlightTape& operator=(const FlightTape&) = delete;
  void on_sample(const Sample& s) override;
  // state.csv of the samples taped (the sweep record's columns: no sigma_cmd, o_des... with a
  // moving reference). Throws OutputError naming the tape's or the CSV's problem.
  void write_csv(const std::string& path);
  SamplesReport report(const RunResult& flown) const { return samples_.report(flown); }

 private:
  void flush();
  void fail(const std::string& what);

  SamplesTracker samples_;
  bool reference_;
  size_t row_;  // Doubles per sample.
  int fd_ = -1;
  std::string dir_, error_;
  std::vector<double> buffer_;
};

}  // namespace hummingbird
