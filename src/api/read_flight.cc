// api::read_flight: a flight's output folder (state.csv and summary.json, as `hummingbird run` or
// write_flight writes them) read back. Numbers are read with from_chars, the exact inverse of the
// writer's shortest round-trip text, so x is the flight's to the bit. A folder Hummingbird did not
// write is refused (InputError naming the file, the line and what was expected).
#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hummingbird/api.h"

namespace hummingbird::api {
namespace {
namespace fs = std::filesystem;

const char* const kNotOurs = " (the folder of one flight, as `hummingbird run` writes it)";

std::string text_of(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "", 0, 0, std::string(fs::exists(file) ? "cannot be read" : "no such file") + kNotOurs);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

nlohmann::json summary_of(const fs::path& file) {
  nlohmann::json j = nlohmann::json::parse(text_of(file), nullptr, false);
  if (j.is_discarded() || !j.is_object())
    throw InputError(file.string(), "", 0, 0, std::string("expected a JSON object") + kNotOurs);
  for (const char* key : {"status", "controller", "version", "message"})
    if (!j.contains(key) || !j[key].is_string())
      throw InputError(file.string(), key, 0, 0, std::string("expected a string: not a Hummingbird summary.json") + kNotOurs);
  for (const char* key : {"provenance", "samples"})
    if (!j.contains(key))
      throw InputError(file.string(), key, 0, 0, std::string("missing: not a Hummingbird summary.json") + kNotOurs);
  return j;
}

// state.csv's rows: each line's numbers, as many as the header's columns.
std::vector<std::vector<double>> rows_of(const fs::path& file, size_t* columns) {
  const std::string text = text_of(file);
  const std::string header = std::string(kStateCsvColumns) + ",ubar1,ubar2,ubar3,ubar4";
  const size_t eol = text.find('\n');
  const std::string first = text.substr(0, eol);
  if (first.compare(0, header.size(), header) != 0 || (first.size() > header.size() && first[header.size()] != ','))
    throw InputError(file.string(), "", 1, 0, "expected the header " + header + " (and more columns)" + kNotOurs);
  *columns = static_cast<size_t>(std::count(first.begin(), first.end(), ',')) + 1;
  std::vector<std::vector<double>> rows;
  size_t at = eol == std::string::npos ? text.size() : eol + 1;
  for (long line = 2; at < text.size(); ++line) {
    const size_t end = std::min(text.find('\n', at), text.size());
    std::vector<double> row;
    const char* p = text.data() + at;
    const char* const stop = text.data() + end;
    while (p < stop) {
      double v = 0;
      const auto r = std::from_chars(p, stop, v);
      if (r.ec != std::errc() || (r.ptr < stop && *r.ptr != ','))
        throw InputError(file.string(), "", static_cast<int>(line), 0,
                         "field " + std::to_string(row.size() + 1) + ": expected a number");
      row.push_back(v);
      p = r.ptr < stop ? r.ptr + 1 : r.ptr;
    }
    if (row.size() != *columns)
      throw InputError(file.string(), "", static_cast<int>(line), 0, std::to_string(row.size()) + " numbers, expected " +
                       std::to_string(*columns) + " (one per header column)");
    rows.push_back(std::move(row));
    at = end + 1;
  }
  return rows;
}

// Columns [first, first + n) of the rows as an N x n matrix.
Eigen::MatrixXd block(const std::vector<std::vector<double>>& rows, int first, int n) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()), n);
  for (size_t i = 0; i < rows.size(); ++i)
    for (int j = 0; j < n; ++j) m(static_cast<Eigen::Index>(i), j) = rows[i][static_cast<size_t>(first + j)];
  return m;
}

// The names of state.csv's columns after ubar4 (its header was checked by rows_of).
std::vector<std::string> extra_names(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string header;
  std::getline(in, header);
  std::vector<std::string> names;
  std::stringstream ss(header);
  for (std::string name; std::getline(ss, name, ',');) names.push_back(name);
  return names.size() > 25 ? std::vector<std::string>(names.begin() + 25, names.end()) : std::vector<std::string>{};
}

}  // namespace

FlightFiles read_flight(const std::string& folder) {
  const fs::path dir = folder;
  if (!fs::is_directory(dir)) throw InputError(folder, "", 0, 0, std::string("expected a folder") + kNotOurs);
  FlightFiles f;
  f.summary = summary_of(dir / "summary.json");
  size_t columns = 0;
  const std::vector<std::vector<double>> rows = rows_of(dir / "state.csv", &columns);
  // state.csv: t, o..w (12), u (4), sigma (4), ubar (4), then optional columns.
  f.t = block(rows, 0, 1).col(0);
  f.x = block(rows, 1, 12);
  f.u = block(rows, 13, 4);
  f.sigma = block(rows, 17, 4);
  f.ubar = block(rows, 21, 4);
  f.extra_columns = extra_names(dir / "state.csv");
  f.extra = block(rows, 25, static_cast<int>(f.extra_columns.size()));
  return f;
}

}  // namespace hummingbird::api
