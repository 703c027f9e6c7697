// The API's outputs of a flight: state.csv (and measured.csv), summary.json, frames, movie and the
// six plots, written into a folder by the same writers `hummingbird run` uses.
#include <filesystem>

#include "figures/plots.h"
#include "hummingbird/api.h"
#include "output/writers.h"

namespace hummingbird::api {
namespace fs = std::filesystem;
namespace {

void write_csv(const Flight& flight, const std::string& dir) {
  CsvWriter csv = CsvWriter::for_scene(dir + "/state.csv", flight.scene);
  std::unique_ptr<MeasuredCsvWriter> measured;
  if (flight.scene.sensors.on()) measured = std::make_unique<MeasuredCsvWriter>(dir + "/measured.csv");
  for (const Sample& s : flight.result.trajectory) {
    csv.on_sample(s);
    if (measured) measured->on_sample(s);
  }
}

void write_media(const Flight& flight, const std::string& dir, const OutputSet& outputs, Written* w) {
  if (flight.frames.empty()) {
    w->warnings.push_back("no frames were recorded: fly with FlyOptions::frames for frames or a movie");
    return;
  }
  MediaOptions media;
  media.frames = outputs.frames;
  media.movie = outputs.movie;
  media.controller = flight.controller;
  media.progress = outputs.progress;
  const MediaResult m = render_frames(flight.scene, flight.frames, dir, media);
  if (!m.error.empty()) throw OutputError(m.error);
  w->frames = m.frames_written;
  w->movie = m.movie_written;
  w->warnings.insert(w->warnings.end(), m.warnings.begin(), m.warnings.end());
}

}  // namespace

Written write_flight(const Flight& flight, const std::string& dir, const OutputSet& outputs) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw OutputError("cannot create the folder '" + dir + "': " + ec.message());
  Written w;
  if ((outputs.csv || outputs.plots) && flight.result.samples > 0 && flight.result.trajectory.empty())
    throw OutputError("this flight kept no samples (flown with FlyOptions::keep_samples = false): there is "
                      "nothing to write in '" + dir + "/state.csv'");
  // The plots are drawn from state.csv.
  if (outputs.csv || outputs.plots) write_csv(flight, dir);
  if (outputs.frames || outputs.movie) write_media(flight, dir, outputs, &w);
  if (outputs.plots) {
    const PlotResult p = write_plots(flight.scene, dir, flight.controller);
    if (!p.error.empty()) throw OutputError(p.error);
    w.plots = p.warnings.empty() && !p.stop_signal;
    w.warnings.insert(w.warnings.end(), p.warnings.begin(), p.warnings.end());
  }
  if (outputs.summary) {
    nlohmann::json summary = flight.summary();
    summary["frames"] = w.frames;
    summary["movie"] = w.movie;
    summary["warnings"] = w.warnings;
    ReservedFile file(dir, "summary.json");
    file.write(summary);
  }
  return w;
}

}  // namespace hummingbird::api
