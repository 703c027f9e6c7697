// Who owns a staging or scratch folder: a process's identity, "PID START BOOT" (its start time in
// clock ticks since boot, /proc/PID/stat field 22, and the boot id), more than a PID, which the
// system reuses; whether that process still runs; and the marker file that carries it.
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "output/folder_entries.h"
#include "output/output_folder.h"

namespace hummingbird {
namespace fs = std::filesystem;
namespace {

// Field 22 of /proc/PID/stat (the start time), or "" when there is no such process.
std::string start_time(long pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat;
  std::getline(in, stat);
  const size_t close = stat.rfind(')');  // The command name (field 2) may hold spaces.
  if (close == std::string::npos) return "";
  std::istringstream rest(stat.substr(close + 1));
  std::string field;
  for (int k = 3; k <= 22 && rest >> field; ++k)
    if (k == 22) return field;
  return "";
}

std::string boot_id() {
  std::ifstream in("/proc/sys/kernel/random/boot_id");
  std::string id;
  std::getline(in, id);
  return id.empty() ? "-" : id;
}

}  // namespace

std::string read_marker(const fs::path& marker) {
  std::ifstream in(marker);
  std::string line;
  std::getline(in, line);
  return line.size() < 200 ? line : "";
}

std::string process_identity() {
  const long pid = ::getpid();
  const std::string start = start_time(pid);
  return std::to_string(pid) + " " + (start.empty() ? "-" : start) + " " + boot_id();
}

bool identity_alive(const std::string& identity, long fallback_pid) {
  std::istringstream in(identity);
  long pid = 0;
  std::string start, boot;
  if (!(in >> pid >> start >> boot) || pid <= 0) {
    if (fallback_pid <= 0) return false;
    return !(::kill(static_cast<pid_t>(fallback_pid), 0) != 0 && errno == ESRCH);
  }
  if (boot != boot_id()) return false;  // Written before the machine restarted.
  const std::string now = start_time(pid);
  if (now.empty()) return false;        // No such process.
  return start == "-" || now == start;  // The same PID, started at another time: another process.
}

void mark_scratch(const std::string& dir) {
  std::ofstream out(dir + "/" + kPartialMarker);
  out << process_identity() << "\n";
}

void remove_dead_scratch(const std::string& dir, const std::string& prefix) {
  std::error_code e;
  for (const auto& entry : fs::directory_iterator(dir, e)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0 || !fs::is_directory(entry.symlink_status(e))) continue;
    const fs::path marker = entry.path() / kPartialMarker;
    if (fs::is_regular_file(fs::symlink_status(marker, e)) && !identity_alive(read_marker(marker)))
      fs::remove_all(entry.path(), e);
  }
}

}  // namespace hummingbird
