// `hummingbird compare`: runs the comparator (reference/comparator.h), prints the four maxima and the
// verdict, and writes DIR/compare.csv (t, both states, the four errors) and DIR/compare.json, staged
// and put in place at the end like `run`'s results.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "app/commands.h"
#include "app/prepare.h"
#include "figures/gnuplot.h"
#include "flight/stop.h"
#include "output/writers.h"
#include "provenance/provenance.h"
#include "reference/compare_files.h"
#include "reference/comparator.h"

namespace hummingbird {
namespace {

class CompareCommand {
 public:
  CompareCommand(const CompareArgs& args, Prepared& prep)
      : args_(args),
        scene_(prep.scene),
        folder_(*prep.folder),
        shown_(folder_.shown()),
        out_(folder_.staging()),
        plugin_(*prep.plugin),
        provenance_(to_json(collect_provenance({{plugin_.name(), plugin_.path()}}))) {}
  int execute();

 private:
  bool finish(nlohmann::json j);
  [[noreturn]] void stuck(const CompareResult& so_far);
  bool write_csv(CompareResult* c);
  bool plot(CompareResult* c);
  void print(const CompareResult& c, bool plotted) const;

  const CompareArgs& args_;
  const Scene& scene_;
  OutputFolder& folder_;
  const std::string shown_, out_;
  const ControllerPlugin& plugin_;
  const nlohmann::json provenance_;  // What the result was computed with: in compare.json.
  std::unique_ptr<ReservedFile> json_file_;
};

// Writes compare.json and puts the folder in place; false (message printed) when it cannot.
bool CompareCommand::finish(nlohmann::json j) {
  j["provenance"] = provenance_;
  try {
    json_file_->write(j);
    for (const auto& w : folder_.commit()) std::fprintf(stderr, "hummingbird compare: warning: %s\n", w.c_str());
    return true;
  } catch (const OutputError& e) {
    std::fprintf(stderr, "hummingbird compare: %s; nothing was put in place, '%s' is as before\n",
                 folder_.display(e.what()).c_str(), shown_.c_str());
    return false;
  }
}

// A controller stuck past controller.time_limit (or after a stop request) on either side.
void CompareCommand::stuck(const CompareResult& so_far) {
  std::fprintf(stderr, "hummingbird compare: %s\n", so_far.message.c_str());
  try {
    write_compare_csv(out_ + "/compare.csv", so_far);
  } catch (const OutputError& e) {
    std::fprintf(stderr, "hummingbird compare: %s\n", e.what());
  }
  finish(compare_json(so_far, scene_, plugin_.name()));
  std::_Exit(so_far.signal ? 128 + so_far.signal : kExitRunFailed);
}

// compare.csv; false (the result marked output_error, the message printed) when it cannot be written.
bool CompareCommand::write_csv(CompareResult* c) {
  try {
    write_compare_csv(out_ + "/compare.csv", *c);
    return true;
  } catch (const OutputError& e) {
    c->status = "output_error";
    c->message = folder_.display(e.what());
    std::fprintf(stderr, "hummingbird compare: %s\n", c->message.c_str());
    return false;
  }
}

// The error plot; whether plots/ holds it.
bool CompareCommand::plot(CompareResult* c) {
  const PlotResult p = write_compare_plot(out_, c->tolerance);
  std::error_code ec;
  const bool plotted = p.error.empty() && !p.stop_signal && std::filesystem::is_directory(out_ + "/plots", ec) &&
                       !std::filesystem::is_empty(out_ + "/plots", ec);
  // Every path as the user will find it: the output folder's, not its staging folder's.
  for (const auto& w : p.warnings)
    std::fprintf(stderr, "hummingbird compare: warning: %s\n", folder_.display(w).c_str());
  if (p.stop_signal) {
    c->status = "interrupted";
    c->signal = p.stop_signal;
    c->stage = "plotting";
    c->message = stop_message(p.stop_signal, "while plotting");
  } else if (!p.error.empty()) {
    c->status = "output_error";
    c->message = folder_.display(p.error);
    std::fprintf(stderr, "hummingbird compare: %s\n", c->message.c_str());
  }
  return plotted;
}

void CompareCommand::print(const CompareResult& c, bool plotted) const {
  std::printf("compare %s (%s, %s) against the hand-derived Euler-angle ODEs, tolerance %g\n",
              scene_.name.c_str(), c.mode.c_str(), plugin_.name().c_str(), c.tolerance);
  std::printf("  %-18s %12s %10s %s\n", "measure", "max error", "at t (s)", "");
  for (int k = 0; k < kMeasures; ++k)
    std::printf("  %-18s %12.3e %10.2f %s %s\n", kMeasureNames[k], c.max_error[k], c.t_max_error[k],
                kMeasureUnits[k], c.max_error[k] <= c.tolerance ? "ok" : "FAIL");
  if (c.status != "completed") std::printf("  status: %s: %s\n", c.status.c_str(), c.message.c_str());
  std::printf("verdict: %s\noutputs: %s/compare.csv, %s/compare.json%s%s%s\n", c.passed() ? "PASSED" : "FAILED",
              shown_.c_str(), shown_.c_str(), plotted ? ", " : "", plotted ? shown_.c_str() : "",
              plotted ? "/plots/" : "");
}

int CompareCommand::execute() {
  try {
    json_file_ =
        std::make_unique<ReservedFile>(out_, "compare.json", ReservedFile::kMinBytes + 2 * scene_.path.size());
  } catch (const OutputError& e) {
    std::cerr << "hummingbird compare: output folder '" << shown_ << "': " << folder_.display(e.what()) << "\n";
    return kExitBadInput;
  }
  CompareResult c = compare_flight(
      scene_, plugin_, args_.mode, args_.tolerance, {}, [this](const CompareResult& so_far) { stuck(so_far); },
      [this](const Scene& s) { return guarded_create(plugin_, s, "compare"); });
  const bool csv_written = write_csv(&c);
  const bool plotted = args_.plots && csv_written && c.status != "interrupted" && plot(&c);
  if (c.status == "interrupted" && c.rows.empty()) {
    std::fprintf(stderr, "hummingbird compare: %s; nothing was put in place\n", c.message.c_str());
    return 128 + c.signal;
  }
  if (!finish(compare_json(c, scene_, plugin_.name()))) return kExitRunFailed;
  if (c.status != "completed" && c.status != "output_error")  // An output error was said already.
    std::fprintf(stderr, "hummingbird compare: %s\n", folder_.display(c.message).c_str());
  print(c, plotted);
  if (c.status == "interrupted") return 128 + c.signal;
  return c.passed() ? kExitOk : kExitRunFailed;
}

}  // namespace

int cmd_compare(const CompareArgs& args, const std::string& exe_dir) {
  Prepared prep;
  PrepareArgs pa{"compare",
                 find_scene(args.scene, exe_dir),
                 args.controller,
                 std::nullopt,
                 args.out,
                 "-compare-" + args.mode,  // Each mode its own folder: neither replaces the other.
                 args.force,
                 false,
                 {"compare.csv", "compare.json", "plots/"},
                 args.set};
  if (const int code = prepare(pa, exe_dir, &prep)) return code;
  return CompareCommand(args, prep).execute();
}

}  // namespace hummingbird
