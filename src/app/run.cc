// `hummingbird run`: everything that can be bad input (scene, plugin, its config, the output folder)
// is checked before the flight (app/prepare.h), so exit 2 never leaves a result. Then the flight
// (through the library, api/hummingbird/api.h), the frames and movie, the plots and summary.json are
// written into a staging folder that is put in place at the end: the output folder holds either the
// previous result or this one, whole. The flight and all after it run in a watched child
// (platform/supervise.h), so a plugin that ends the process still leaves a summary and exit status 1.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "app/commands.h"
#include "app/prepare.h"
#include "figures/plots.h"
#include "flight/stop.h"
#include "host/plugin_fault.h"
#include "hummingbird/api.h"
#include "output/writers.h"
#include "platform/progress_bar.h"
#include "platform/supervise.h"
#include "provenance/provenance.h"
#include "render/media.h"

namespace hummingbird {
namespace {

// "reached the target at t = ... s", or "did not reach the target (final distance ... m)".
std::string target_line(const TargetReport& t) {
  char buf[128];
  if (t.reached)
    std::snprintf(buf, sizeof buf, "reached the target at t = %g s", *t.settle_time);
  else if (t.final_position_error)
    std::snprintf(buf, sizeof buf, "did not reach the target (final distance %.4g m)", *t.final_position_error);
  else
    std::snprintf(buf, sizeof buf, "did not reach the target (no sample was flown)");
  return buf;
}

// What the stages after the flight (frames, movie, plots) made of its outcome.
struct AfterFlight {
  Outcome outcome = Outcome::kCompleted;
  std::string message, stage;
  int signal = 0;
  std::vector<std::string> warnings;
  MediaResult media;
  bool plots_written = false;
  bool go_on() const { return outcome != Outcome::kInterrupted && outcome != Outcome::kOutputError; }
  void stop(int sig, const std::string& where, const std::string& what) {
    outcome = Outcome::kInterrupted;
    signal = sig;
    stage = where;
    message = what;
  }
  void fail(const std::string& where, const std::string& what) {
    outcome = Outcome::kOutputError;
    stage = where;
    message = what;
  }
};

class RunCommand {
 public:
  RunCommand(const RunArgs& args, Prepared& prep)
      : args_(args),
        scene_(prep.scene),
        folder_(*prep.folder),
        shown_(folder_.shown()),
        out_(folder_.staging()),
        controller_(*prep.controller),
        name_(prep.plugin->name()),
        provenance_(to_json(collect_provenance({{name_, prep.plugin->path()}}))) {}
  int execute();

 private:
  bool open_files();
  bool finish(nlohmann::json summary);
  int died_unseen(const ChildEnd& end);
  [[noreturn]] void stuck(const RunResult& so_far, const SamplesReport& samples);
  void render_stage(const api::Flight& flight, AfterFlight* after);
  void start_plot_gnuplots();
  void plot_stage(AfterFlight* after);
  int report(const api::Flight& flight, AfterFlight& after);
  bool render() const { return args_.frames || args_.movie; }

  const RunArgs& args_;
  const Scene& scene_;
  OutputFolder& folder_;
  const std::string shown_, out_;
  ControllerPlugin::Instance& controller_;
  const std::string name_;
  const nlohmann::json provenance_;  // What the result was computed with: in summary.json.
  std::unique_ptr<ReservedFile> summary_file_;
  std::unique_ptr<CsvWriter> csv_;
  std::unique_ptr<MeasuredCsvWriter> measured_;
  std::vector<StartedGnuplot> gnuplots_;  // The plots', started while the flight flies.
  DoneNote note_;
};

// summary.json's room, state.csv and measured.csv; false (the message printed) when they cannot be.
bool RunCommand::open_files() {
  try {
    // The summary holds the scene and its controller config: reserve room for them twice over.
    summary_file_ = std::make_unique<ReservedFile>(
        out_, "summary.json",
        ReservedFile::kMinBytes + 2 * (scene_.controller.config_json.size() + scene_.path.size()));
    csv_ = std::make_unique<CsvWriter>(out_ + "/state.csv", scene_.effects.motors.on(), scene_.reference.moving());
    if (scene_.sensors.on()) measured_ = std::make_unique<MeasuredCsvWriter>(out_ + "/measured.csv");
  } catch (const OutputError& e) {
    std::cerr << "hummingbird run: output folder '" << shown_ << "': " << folder_.display(e.what()) << "\n";
    return false;
  }
  return true;
}

// Writes summary.json and puts the folder in place; false (with the message printed) when the
// summary cannot be written, in which case nothing is put in place.
bool RunCommand::finish(nlohmann::json summary) {
  summary["provenance"] = provenance_;
  try {
    summary_file_->write(summary);
  } catch (const OutputError& e) {
    std::fprintf(stderr, "hummingbird run: %s; nothing was put in place, '%s' is as before\n",
                 folder_.display(e.what()).c_str(), shown_.c_str());
    return false;
  }
  try {
    for (const auto& w : folder_.commit()) std::fprintf(stderr, "hummingbird run: warning: %s\n", w.c_str());
    // A re-run that writes less (--no-movie, --no-frames, --no-plots) says what went with the old.
    std::string gone;
    for (const std::string& r : folder_.removed()) gone += (gone.empty() ? "" : ", ") + r;
    if (!gone.empty())
      std::fprintf(stderr, "hummingbird run: replaced the previous results in %s; this run has no %s\n",
                   shown_.c_str(), gone.c_str());
  } catch (const OutputError& e) {
    std::fprintf(stderr, "hummingbird run: %s\n", e.what());
    return false;
  }
  return true;
}

// The run's child died where no handler could see it (SIGKILL, a plugin's _exit()): the summary
// says so with what is known (the samples are in state.csv as far as they were written).
int RunCommand::died_unseen(const ChildEnd& end) {
  RunResult died;
  died.outcome = Outcome::kControllerError;
  died.message = "controller '" + name_ + "' ended the process during the flight (" + end.how() +
                 "; a plugin's _exit() or SIGKILL cannot be caught, so t is not known; state.csv holds the "
                 "samples written before)";
  nlohmann::json summary = summary_json(scene_, name_, died);
  summary["stage"] = "flight";
  std::fprintf(stderr, "hummingbird run: %s\n", died.message.c_str());
  finish(summary);
  return kExitRunFailed;
}

// A controller stuck in update() (past its time limit, or after a stop request), or a plugin that
// ends the process (host/plugin_fault.h): the summary is written from the watchdog's (or the
// flight's) thread, the folder put in place, then the process ends.
void RunCommand::stuck(const RunResult& so_far, const SamplesReport& samples) {
  nlohmann::json summary = summary_json(scene_, name_, so_far, samples);
  summary["stage"] = "flight";
  summary["message"] = so_far.signal ? so_far.message
                       : ended_the_process(so_far.message) ? "controller '" + name_ + "' " + so_far.message
                                                           : "controller '" + name_ + "': " + so_far.message;
  std::fprintf(stderr, "hummingbird run: %s\n", summary["message"].get<std::string>().c_str());
  const bool ok = finish(summary);
  (void)ok;
  note_.send();
  std::_Exit(so_far.signal ? 128 + so_far.signal : kExitRunFailed);
}

// Frames and movie show whatever was flown, also when the run stopped early; not after a stop
// request or a write error.
void RunCommand::render_stage(const api::Flight& flight, AfterFlight* after) {
  if (!after->go_on() || !render() || flight.frames.empty()) return;
  const bool bar = args_.progress && ::isatty(STDERR_FILENO);
  try {
    MediaOptions options{args_.frames, args_.movie, bar ? progress_bar : nullptr, name_};
    after->media = render_frames(scene_, flight.frames, out_, options);
    const MediaResult& media = after->media;
    after->warnings = media.warnings;
    if (media.stop_signal)
      after->stop(media.stop_signal, media.stage,
                  stop_message(media.stop_signal, "while " + media.stage + " frames, after " +
                                                      std::to_string(media.frames_written) + " frames"));
    else if (!media.error.empty())
      after->fail(media.stage, media.error);
  } catch (const std::exception& e) {
    after->warnings.push_back(std::string("rendering failed: ") + e.what());
  }
}

// One gnuplot per core (as plot_stage draws with), started now: each loads its libraries and fonts
// (about 35 ms) while the flight flies on one core, then waits on its input at no cost.
void RunCommand::start_plot_gnuplots() {
  if (!args_.plots) return;
  const int n = gnuplot_processes(plot_files(scene_.reference.moving()).size(), 0);
  gnuplots_.reserve(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) gnuplots_.emplace_back(out_);
}

void RunCommand::plot_stage(AfterFlight* after) {
  if (!args_.plots || !after->go_on()) return;
  const PlotResult p = write_plots(scene_, out_, name_, 0, &gnuplots_);
  if (p.stop_signal)
    after->stop(p.stop_signal, "plotting", stop_message(p.stop_signal, "while plotting"));
  else if (!p.error.empty())
    after->fail("plotting", p.error);
  after->plots_written = p.warnings.empty() && !p.stop_signal && p.error.empty();
  after->warnings.insert(after->warnings.end(), p.warnings.begin(), p.warnings.end());
}

// summary.json, the folder put in place, and the lines on stdout.
int RunCommand::report(const api::Flight& flight, AfterFlight& after) {
  const RunResult& result = flight.result;
  RunResult final_result = result;
  final_result.outcome = after.outcome;
  const std::string message = folder_.display(after.message);
  for (std::string& w : after.warnings) w = folder_.display(w);
  final_result.message = message;
  // The target as the flight left it (flight.report): a failure to render or plot afterwards does
  // not undo it.
  nlohmann::json summary = summary_json(scene_, name_, final_result, flight.report);
  if (!after.stage.empty()) summary["stage"] = after.stage;
  summary["frames"] = after.media.frames_written;
  summary["movie"] = after.media.movie_written;
  summary["warnings"] = after.warnings;
  summary["render_wall_time_s"] = after.media.wall_time_s;
  for (const auto& w : after.warnings) std::fprintf(stderr, "hummingbird run: warning: %s\n", w.c_str());
  if (!final_result.ok()) std::fprintf(stderr, "hummingbird run: %s\n", message.c_str());
  if (!finish(summary)) return kExitRunFailed;

  std::printf("%s: %s with %s, %s; %ld samples in %.3f s wall\n", scene_.name.c_str(),
              to_string(after.outcome), name_.c_str(), target_line(flight.report.target).c_str(),
              result.samples, result.wall_time_s);
  const char* s = shown_.c_str();
  std::printf("outputs: %s/state.csv, %s/summary.json", s, s);
  if (after.media.frames_written) std::printf(", %s/frames/ (%d frames)", s, after.media.frames_written);
  if (after.media.movie_written) std::printf(", %s/movie.mp4", s);
  if (after.plots_written) std::printf(", %s/plots/", s);
  std::printf("\n");
  if (after.outcome == Outcome::kInterrupted) return 128 + after.signal;
  return final_result.ok() ? kExitOk : kExitRunFailed;
}

int RunCommand::execute() {
  if (!open_files()) return kExitBadInput;
  {
    ChildEnd end;
    if (!fork_watched(&note_, &end)) {
      if (end.done) {
        folder_.keep_staging();  // The child put its result in place.
        std::_Exit(end.code);
      }
      csv_.reset();
      measured_.reset();
      return died_unseen(end);
    }
  }
  api::FlyOptions options;
  options.observers = {csv_.get()};
  if (measured_) options.observers.push_back(measured_.get());
  options.frames = render();
  // Nothing is kept of the samples but what the outputs need: state.csv (and measured.csv) are
  // written as they come, the plots read state.csv back, frames are taken at frame times and the
  // summary's figures are flight.report's. Memory is flat in the flight's length.
  options.keep_samples = false;
  options.on_stuck = [this](const RunResult& so_far, const SamplesReport& samples) {
    stuck(so_far, samples);
  };
  start_plot_gnuplots();
  const api::Flight flight = api::fly(scene_, controller_, name_, options);
  csv_.reset();
  measured_.reset();

  const RunResult& result = flight.result;
  AfterFlight after;
  after.outcome = result.outcome;
  after.message = result.message;
  after.stage = result.ok() ? "" : "flight";
  after.signal = result.signal;
  render_stage(flight, &after);
  plot_stage(&after);
  // A stop before the first sample was flown: nothing to show, so the previous results stay.
  if (after.outcome == Outcome::kInterrupted && result.samples == 0) {
    std::fprintf(stderr, "hummingbird run: %s; nothing was put in place\n", after.message.c_str());
    return 128 + after.signal;
  }
  return report(flight, after);
}

}  // namespace

int cmd_run(const RunArgs& args, const std::string& exe_dir) {
  Prepared prep;
  PrepareArgs pa{"run",
                 find_scene(args.scene, exe_dir),
                 args.controller,
                 args.duration,
                 args.out,
                 "",
                 args.force,
                 args.frames || args.movie,
                 {"state.csv", "measured.csv", "summary.json", "movie.mp4", "frames/", "plots/"},
                 args.set};
  if (const int code = prepare(pa, exe_dir, &prep)) return code;
  return RunCommand(args, prep).execute();
}

}  // namespace hummingbird
