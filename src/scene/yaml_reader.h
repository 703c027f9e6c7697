// The reading of checked keys that every YAML input of Hummingbird shares (scenes, sweep files):
// each failure is an InputError naming the file, the key, the line and column, and what was
// expected; unknown keys suggest the nearest known one. Readers of one kind of file add their own
// checks on top (SceneReader in scene_reader.h, SweepReader in sweep_file.cc).
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "scene/scene_error.h"

namespace hummingbird {

// Text from a file as it goes into a message: at most 80 characters, then how long it was.
std::string shown_text(const std::string& text);

class YamlReader {
 public:
  explicit YamlReader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& key, const std::string& msg) const;
  // n is a mapping whose keys are all in allowed.
  void map(const YAML::Node& n, const std::string& key, const std::vector<std::string>& allowed) const;
  // A finite number. A decimal beyond what a double holds (1e309) or so small that it would read as 0
  // (1e-400) is refused, saying so.
  double number(const YAML::Node& n, const std::string& key) const;
  // A whole number in [lo, hi], read exactly from the text (9007199254740993 is not 2^53): decimal
  // digits, or a decimal like 1e3 or 20.0 whose value is whole.
  long long whole(const YAML::Node& n, const std::string& key, long long lo, long long hi) const;
  // A non-empty text.
  std::string string(const YAML::Node& n, const std::string& key) const;
  // "a.b" (or "b" when a is empty).
  static std::string join(const std::string& a, const std::string& b) { return a.empty() ? b : a + "." + b; }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

}  // namespace hummingbird
