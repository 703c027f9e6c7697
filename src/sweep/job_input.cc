// A sweep's input, checked on every rank before any flight: the sweep file, the base scene, each
// controller plugin (opened once) and its create() on the first flight of its controller; then the
// provenance every rank must share with rank 0. Under MPI every verdict is collective: each rank
// reaches it, rank 0 decides (the first rank with a problem) and all act alike.
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

#include "flight/stop.h"
#include "scene/scene_overrides.h"
#include "sweep/job.h"

namespace hummingbird {
namespace {

// A create() that did not return in time (or after a stop request): its message, and the signal.
struct CreateStuck {
  std::string message;
  int signal = 0;
};

// plugin.create() for the scene on a thread of its own, held to controller.time_limit and ended by a
// stop request, as a flight's calls are. A create() that does not return is left to its thread with
// the plugin, which it still uses (the plugin is never unloaded), and CreateStuck is thrown.
void guarded_check_create(std::unique_ptr<ControllerPlugin>& plugin, const Scene& scene) {
  struct Call {
    std::mutex m;
    std::condition_variable cv;
    bool done = false;
    std::exception_ptr error;
    CreateStuck stuck;
  };
  auto call = std::make_shared<Call>();
  ControllerWatchdog watchdog(
      scene.controller.time_limit,
      [call](const std::string& message, int signal) {
        std::lock_guard<std::mutex> lock(call->m);
        if (!call->done && call->stuck.message.empty()) call->stuck = {message, signal};
        call->cv.notify_all();
      },
      "create()");
  const ControllerPlugin* p = plugin.get();
  watchdog.arm(0);
  std::thread thread([call, p, scene] {
    std::exception_ptr error;
    try {
      p->create(scene.vehicle, scene.controller.config_json, scene.simulation.dt, start_reference(scene));
    } catch (...) {
      error = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(call->m);
    call->done = true;
    call->error = error;
    call->cv.notify_all();
  });
  std::unique_lock<std::mutex> lock(call->m);
  call->cv.wait(lock, [&] { return call->done || !call->stuck.message.empty(); });
  const bool done = call->done;
  lock.unlock();
  watchdog.disarm();
  if (!done) {
    thread.detach();
    plugin.release();  // Still in use by the stuck call.
    throw call->stuck;
  }
  thread.join();
  if (call->error) std::rethrow_exception(call->error);
}

// Where controllers[c] is blamed: the sweep file's entry, or the base scene's controller.plugin.
InputError blame_controller(const Sweep& sweep, size_t c, const std::string& message) {
  const SweepController& sc = sweep.controllers[c];
  if (sc.plugin.empty()) return InputError(sweep.scene_path, "controller.plugin", 0, 0, message);
  return InputError(sweep.path, "controllers[" + std::to_string(c) + "]", sc.line, sc.column, message);
}

// A config create() refused: blamed on the first axis that varies the config, else on the scene's.
InputError blame_config(const Sweep& sweep, const ConfigRejected& e) {
  for (size_t i = 0; i < sweep.axes.size(); ++i)
    if (sweep.axes[i].key.rfind("controller.config.", 0) == 0)
      return InputError(sweep.path, "vary[" + std::to_string(i) + "].key", sweep.axes[i].line,
                        sweep.axes[i].column, sweep.axes[i].key + ": " + e.what());
  return InputError(sweep.scene_path, "controller.config", 0, 0, e.what());
}

// Loads controllers[c] and creates it for its first flight. Throws InputError, CreateStuck.
void load_controller(SweepJob& job, size_t c, std::string* stage) {
  const Sweep& sweep = job.sweep;
  const SweepController& sc = sweep.controllers[c];
  const std::string name = sc.plugin.empty() ? sweep.base.controller.plugin : sc.plugin;
  try {
    *stage = "while loading controller '" + name + "'";
    job.plugins.push_back(std::make_unique<ControllerPlugin>(resolve_plugin(name, job.req.plugin_dir)));
    *stage = "inside the create() of controller '" + name + "'";
    const FlightScenes f = make_flight(sweep, static_cast<long>(c) * sweep.points());
    guarded_check_create(job.plugins.back(), f.nominal);
  } catch (const ConfigRejected& e) {
    throw blame_config(sweep, e);
  } catch (const PluginLoadError& e) {
    throw blame_controller(sweep, c, e.what());
  }
  // results.csv and sweep.json tell controllers apart by the name the plugin reports.
  const ControllerPlugin& last = *job.plugins.back();
  for (size_t other = 0; other + 1 < job.plugins.size(); ++other)
    if (job.plugins[other]->name() == last.name())
      throw blame_controller(sweep, c,
                             "controller '" + last.name() + "' (" + last.path() +
                                 ") has the same name as controllers[" + std::to_string(other) + "] (" +
                                 job.plugins[other]->path() + "); the results could not tell them apart");
}

// The sweep file, its scene and every controller. *stage: what it was doing, for a stop's message.
void read_input(SweepJob& job, std::string* stage) {
  *stage = "while reading the sweep file and its scene";
  job.sweep = load_sweep(job.req.sweep, job.req.data_dir, parse_overrides(job.req.set));
  if (job.root)
    for (const auto* list : {&job.sweep.base.warnings, &job.sweep.warnings})
      for (const auto& w : *list) job.warn(w);
  if (!job.sweep.scene_installed.empty() && job.root)
    job.say("'" + job.sweep.scene_installed + "' is not there; using the installed scene " +
            job.sweep.scene_path);
  for (size_t c = 0; c < job.sweep.controllers.size(); ++c) load_controller(job, c, stage);
  for (const auto& p : job.plugins) job.row_names.push_back(csv_safe(p->name()));
}

std::string joined(const std::vector<std::string>& phrases) {
  std::string s;
  for (const std::string& p : phrases) s += (s.empty() ? "" : "; ") + p;
  return s;
}

// Every rank (collective): each rank's provenance against rank 0's. On rank 0, the refusal naming
// the first rank that would fly other input ("" when none) and a warning per numeric difference.
std::string check_ranks(SweepJob& job) {
  const std::vector<std::string> all = job.cluster.gather(json_line(to_json(job.provenance)));
  std::string refusal;
  for (size_t r = 1; r < all.size(); ++r) {
    Provenance other;
    try {
      other = provenance_from_json(nlohmann::json::parse(all[r]));
    } catch (const std::exception&) {
    }
    const std::string rank = "rank " + std::to_string(r);
    const ProvenanceDiff d = compare_provenance(job.provenance, other, "on rank 0", "on " + rank);
    if (!d.refused.empty() && refusal.empty())
      refusal = rank + " would fly other input than rank 0: " + joined(d.refused);
    for (const std::string& w : d.warnings)
      job.warnings.push_back(rank + " flies with another numeric environment than rank 0: " + w);
  }
  return refusal;
}

// What this rank flies with: the sweep file and base scene as read, and every plugin file.
Provenance sweep_provenance(const Sweep& s, const std::vector<std::unique_ptr<ControllerPlugin>>& plugins) {
  std::vector<NamedFile> files;
  for (const auto& p : plugins) files.push_back({p->name(), p->path()});
  std::vector<NamedFile> inputs = {{"sweep file", s.path, &s.text}, {"base scene", s.scene_path, &s.scene_text}};
  // The --set overrides as an input of their own (only when given: a sweep without is as before), so a
  // --resume with other overrides is refused as one with another scene is.
  if (!s.overrides.empty()) inputs.push_back({"--set overrides", kSetOption, &s.overrides_text});
  return collect_provenance(files, inputs);
}

}  // namespace

std::optional<SweepReport> agreed(SweepJob& job, int code, const std::string& message,
                                  std::exception_ptr error) {
  int verdict = code;
  std::string text = message;
  int from = 0;
  if (job.cluster.distributed()) {
    const std::vector<std::string> all = job.cluster.gather(std::to_string(code) + "\n" + message);
    std::string said = "0\n";
    text.clear();
    for (int r = 0; job.root && r < job.ranks; ++r)
      if (std::atoi(all[r].c_str()) != 0) {
        said = all[r];
        from = r;
        text = said.substr(said.find('\n') + 1);
        break;
      }
    job.cluster.broadcast(said);
    verdict = std::atoi(said.c_str());
  }
  if (verdict == 0) return std::nullopt;
  const std::string shown = text.empty() || from == 0 ? text : "rank " + std::to_string(from) + ": " + text;
  if (verdict == kSweepBadInput) {
    if (error && job.root && from == 0) std::rethrow_exception(error);
    throw SweepInputError(shown);
  }
  SweepReport report;
  report.exit_status = verdict;
  report.signal = verdict - 128;
  report.stopped = true;
  report.message = shown;
  report.worker_rank = !job.root;
  return report;
}

std::optional<SweepReport> check_input(SweepJob& job) {
  std::string stage, problem;
  std::exception_ptr error;
  int code = 0;
  try {
    read_input(job, &stage);
  } catch (const InputError& e) {
    problem = e.what();
    error = std::current_exception();
    code = kSweepBadInput;
  } catch (const CreateStuck& e) {  // Its own message: it is not stopped by a stop's message below.
    problem = e.message;
    error = std::make_exception_ptr(SweepInputError(e.message));
    code = e.signal ? 128 + e.signal : kSweepBadInput;
    stage.clear();
  }
  if (const int sig = stop_signal(); sig && !stage.empty()) {  // Also when it cut a read short.
    code = 128 + sig;
    problem = stop_message(sig, stage + ", before the first flight; nothing was written");
  }
  if (auto stop = agreed(job, code, problem, error)) return stop;
  // Every rank flies the same bytes as rank 0 (sweep file, base scene, plugins, program), or none flies.
  job.provenance = sweep_provenance(job.sweep, job.plugins);
  if (job.cluster.distributed()) {
    const std::string refusal = check_ranks(job);
    if (auto stop = agreed(job, refusal.empty() ? 0 : kSweepBadInput, refusal, nullptr)) return stop;
  }
  for (size_t c = 0; c < job.plugins.size(); ++c) {
    Provenance one = job.provenance;
    one.plugins = {job.provenance.plugins[c]};
    job.flight_provenance.push_back(to_json(one));
  }
  return std::nullopt;
}

}  // namespace hummingbird
