// The one error type of bad input: it names the file, the key, the line and column, and what was
// expected. The app prints what() and exits with status 2.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace hummingbird {

class InputError : public std::runtime_error {
 public:
  // line and column are 1-based; 0 means unknown.
  InputError(const std::string& file, const std::string& key, int line, int column,
             const std::string& what_expected);
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }
  int line() const { return line_; }
  int column() const { return column_; }
  // What was expected, without the file, line and key.
  const std::string& expected() const { return expected_; }

 private:
  std::string file_, key_, expected_;
  int column_;
  int line_;
};

// The candidate nearest to `word` by edit distance, or "" when none is close enough to suggest.
std::string nearest(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace hummingbird
