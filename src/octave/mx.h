// Small helpers between the library's types and MEX arrays: strings in, Eigen matrices and JSON text
// out, and a struct built field by field. Plain mex.h (MATLAB's API as Octave provides it).
#pragma once

#include <Eigen/Dense>
#include <stdexcept>
#include <string>
#include <vector>

#include "mex.h"

namespace hummingbird::octave {

// A bad argument to one of the functions: raised in Octave as error("hummingbird:usage", ...).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The text of a char row vector argument; what names it in the error (e.g. "scene_path").
std::string string_arg(const mxArray* a, const char* what);
bool is_string(const mxArray* a);

mxArray* to_mx(const Eigen::MatrixXd& m);
mxArray* to_mx(double x);
mxArray* to_mx(const std::string& s);

// A 1x1 struct with fields added in order.
class StructBuilder {
 public:
  void add(const char* name, mxArray* value);
  mxArray* release();  // The struct; the builder is empty afterwards.
  ~StructBuilder();

 private:
  std::vector<std::string> names_;
  std::vector<mxArray*> values_;
};

}  // namespace hummingbird::octave
