// The reader of a reference: file: CSV (see docs/references.md): a header t,o1,o2,o3 or
// t,o1,o2,o3,yaw, then one row per time; blank lines and lines starting with '#' are skipped. Every
// field is a finite number within the reference caps (scene.h), the times strictly increasing from 0
// or later; each problem is an InputError naming the CSV file, its line, the column and what was
// expected. The file is read like a scene file (no devices, at most kMaxReferenceFileBytes).
#include <charconv>
#include <cmath>
#include <string_view>

#include "scene/scene_reader.h"
#include "scene/scene_sections.h"
#include "scene/yaml_document.h"

namespace hummingbird {
namespace {

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

struct Field {
  std::string_view text;
  int column;  // 1-based character column where the field starts.
};

std::vector<Field> split(std::string_view line) {
  std::vector<Field> out;
  size_t start = 0;
  for (;;) {
    const size_t comma = line.find(',', start);
    const std::string_view raw =
        line.substr(start, comma == std::string_view::npos ? line.npos : comma - start);
    const size_t lead = raw.find_first_not_of(" \t");
    out.push_back({trimmed(raw), static_cast<int>(start + (lead == std::string_view::npos ? 0 : lead)) + 1});
    if (comma == std::string_view::npos) return out;
    start = comma + 1;
  }
}

class CsvReader {
 public:
  explicit CsvReader(std::string path) : path_(std::move(path)) {}
  [[noreturn]] void fail(int line, const std::string& column, int col, const std::string& msg) const {
    throw InputError(path_, column, line, col, msg);
  }
  // A finite number of magnitude at most max (>= 0 when non_negative), `what` naming it for messages.
  double number(const Field& f, int line, const std::string& column, double max, bool non_negative,
                const std::string& what) const {
    std::string_view t = f.text;
    if (!t.empty() && t.front() == '+') t.remove_prefix(1);
    double x = 0;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), x);
    const std::string got = ", got '" + shown_text(std::string(f.text)) + "'";
    if (ec == std::errc::result_out_of_range)
      fail(line, column, f.column,
           "expected " + what + "; the number is outside what a double can hold" + got);
    if (ec != std::errc() || end != t.data() + t.size() || !std::isfinite(x))
      fail(line, column, f.column, "expected a finite number (" + what + ")" + got);
    if (std::abs(x) > max || (non_negative && x < 0))
      fail(line, column, f.column,
           "expected " + what + " from " + (non_negative ? "0" : format_number(-max)) + " to " +
               format_number(max) + got);
    return x;
  }

 private:
  std::string path_;
};

}  // namespace

void read_reference_csv(const std::string& path, ReferenceSpec* s) {
  const std::string text = read_input_file(path, "reference file", "CSV", kMaxReferenceFileBytes);
  const CsvReader csv(path);
  std::vector<std::string> header;
  int line_no = 0;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string_view line(text.data() + start, end - start);
    start = end + 1;
    ++line_no;
    if (trimmed(line).empty() || trimmed(line).front() == '#') continue;
    const std::vector<Field> fields = split(line);
    if (header.empty()) {
      for (const Field& f : fields) header.emplace_back(f.text);
      if (header != std::vector<std::string>{"t", "o1", "o2", "o3"} &&
          header != std::vector<std::string>{"t", "o1", "o2", "o3", "yaw"})
        csv.fail(line_no, "", 1,
                 "expected the header t,o1,o2,o3 or t,o1,o2,o3,yaw (t in s; o in m, frame 0, z down; yaw in "
                 "rad), got '" +
                     shown_text(std::string(trimmed(line))) + "'");
      continue;
    }
    if (fields.size() != header.size())
      csv.fail(line_no, "", 1,
               "expected " + std::to_string(header.size()) + " comma-separated numbers (" +
                   (header.size() == 5 ? "t,o1,o2,o3,yaw" : "t,o1,o2,o3") + "), got " +
                   std::to_string(fields.size()));
    if (s->times.size() >= static_cast<size_t>(kMaxReferencePoints))
      csv.fail(line_no, "", 1,
               "more than " + std::to_string(kMaxReferencePoints) + " rows, the most a reference may have");
    const double t = csv.number(fields[0], line_no, "t", kMaxReferenceTime, true, "a time (s)");
    if (!s->times.empty() && !(t > s->times.back()))
      csv.fail(line_no, "t", fields[0].column,
               "expected times strictly increasing, got t = " + format_number(t) +
                   " after t = " + format_number(s->times.back()));
    Eigen::Vector3d o;
    for (int i = 0; i < 3; ++i)
      o(i) =
          csv.number(fields[1 + i], line_no, header[1 + i], kMaxReferenceDistance, false, "a position (m)");
    s->times.push_back(t);
    s->points.push_back(o);
    if (header.size() == 5)
      s->file_yaw.push_back(csv.number(fields[4], line_no, "yaw", kMaxReferenceAngle, false, "a yaw (rad)"));
  }
  if (header.empty())
    csv.fail(0, "", 0, "expected the header t,o1,o2,o3 or t,o1,o2,o3,yaw, then rows; the file has none");
  if (s->times.size() < 2)
    csv.fail(line_no, "", 0,
             "expected at least 2 rows after the header, got " + std::to_string(s->times.size()));
}

}  // namespace hummingbird
