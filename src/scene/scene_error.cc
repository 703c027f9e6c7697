// Formats bad-input messages as "file:line:column: key: what was expected" and suggests near keys.
#include "scene/scene_error.h"

#include <algorithm>
#include <vector>

namespace hummingbird {
namespace {

std::string format(const std::string& file, const std::string& key, int line, int column,
                   const std::string& msg) {
  std::string out = file;
  if (line > 0) out += ":" + std::to_string(line);
  if (line > 0 && column > 0) out += ":" + std::to_string(column);
  out += ": ";
  if (!key.empty()) out += key + ": ";
  return out + msg;
}

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

}  // namespace

InputError::InputError(const std::string& file, const std::string& key, int line, int column,
                       const std::string& what_expected)
    : std::runtime_error(format(file, key, line, column, what_expected)),
      file_(file),
      key_(key),
      expected_(what_expected),
      column_(column),
      line_(line) {}

std::string nearest(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  size_t best_d = word.size() / 2 + 2;  // Farther than this is no useful suggestion.
  for (const auto& c : candidates) {
    const size_t d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

}  // namespace hummingbird
