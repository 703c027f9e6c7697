// The flights in a child process that this one watches (request.supervise; forked where no other
// thread runs, never under MPI). A plugin that ends the child (exit, abort, a fatal signal) has its
// flight journaled as controller_error by the fault handler; the child is then started again for the
// flights left, so one command finishes the sweep whatever a plugin does. A child that died without
// saying why (SIGKILL, _exit) is started again flying one flight at a time; then the first flight it
// had not finished is the one that ended it, and it is recorded as such. This costs a fork per plugin
// crash, not per flight.
#include <algorithm>
#include <fstream>

#include "sweep/job.h"

namespace hummingbird {
namespace {

// Every row a dead child journaled; how many were new.
size_t take_journaled(SweepJob& job) {
  const size_t before = job.rows.size();
  std::ifstream jin(job.journal ? job.journal->path() : std::string());
  std::string line;
  for (int k = 0; k < 2 && std::getline(jin, line);) ++k;  // The fingerprint and the header.
  while (std::getline(jin, line) && !jin.eof())
    if (std::optional<Row> r = parse_row(line, job.sweep, job.row_names);
        r && !job.rows.count(row_index(line))) {
      job.failures += r->failure();
      ++job.finished;
      ++job.journaled;
      job.rows[row_index(line)] = std::move(*r);
    }
  return job.rows.size() - before;
}

// A child flying one flight at a time, in todo's order, died without a word: the first flight it did
// not finish ended it. Records that flight as controller_error; false when there is none.
bool blame_first_unfinished(SweepJob& job, const ChildEnd& end) {
  const auto it = std::find_if(job.todo.begin(), job.todo.end(), [&](long i) { return !job.rows.count(i); });
  if (it == job.todo.end()) return false;
  FlightRecord rec;
  rec.index = *it;
  rec.controller = static_cast<int>(*it / job.sweep.points());
  rec.values = job.sweep.values(*it % job.sweep.points());
  rec.status = to_string(Outcome::kControllerError);
  rec.verdict = flight_verdict(rec.status, rec.metrics, job.sweep.success);
  Row row = make_row(rec, job.row_names[rec.controller], job.sweep.tracks);
  const std::string why = "flight " + std::to_string(*it) + ": controller '" + job.name_of(rec.controller) +
                          "' ended the process while flying it (" + end.how() +
                          "; a plugin's _exit() or SIGKILL cannot be caught, so t is not known); recorded "
                          "as controller_error, the flights left are flown on";
  job.say(why);
  job.plugin_faults.push_back(why);
  try {
    if (job.journal) job.journal->write_row(row.text.data(), row.text.size());
    ++job.journaled;
  } catch (const OutputError&) {
  }
  job.failures += row.failure();
  ++job.finished;
  job.rows[*it] = std::move(row);
  return true;
}

SweepReport child_ended(SweepJob& job, int code) {
  job.folder->keep_staging();  // The child put the results in place, or kept its journal.
  SweepReport report;
  report.exit_status = code;
  report.ended_in_child = true;
  return report;
}

}  // namespace

std::optional<SweepReport> supervise_flights(SweepJob& job) {
  if (!job.req.supervise || job.cluster.mpi()) return std::nullopt;  // Forking an MPI process is not safe.
  for (;;) {
    ChildEnd end;
    if (fork_watched(&job.note, &end)) return std::nullopt;  // The child (or no child could be made).
    if (end.done) return child_ended(job, end.code);
    const bool explained = take_journaled(job) > 0 && !end.said.empty();
    if (!end.said.empty()) job.plugin_faults.push_back(end.said);
    if (!explained && job.opts.jobs > 1) {
      job.opts.jobs = 1;
      job.say("the flights' process ended (" + end.how() +
              ") without saying why; flying the rest one at a time to find the flight that ended it");
    } else if (!explained && !blame_first_unfinished(job, end)) {
      // It died outside any flight: say so and keep the journal rather than try for ever.
      job.say("the flights' process ended (" + end.how() + ") after its last flight; the " +
              std::to_string(job.journaled) + " finished flights are kept in '" + job.folder->staging() +
              "/" + kJournal + "': run the same command with --resume to finish");
      return child_ended(job, kSweepRunFailed);
    }
    job.todo.clear();
    for (long i = 0; i < job.sweep.flights(); ++i)
      if (!job.rows.count(i)) job.todo.push_back(i);
  }
}

}  // namespace hummingbird
