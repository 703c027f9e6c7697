// The MEX array helpers of mx.h.
#include "mx.h"

#include <cstring>

namespace hummingbird::octave {

bool is_string(const mxArray* a) { return a && mxIsChar(a) && mxGetM(a) <= 1; }

std::string string_arg(const mxArray* a, const char* what) {
  if (!is_string(a)) throw UsageError(std::string(what) + ": expected a string (a char row vector)");
  char* text = mxArrayToString(a);
  if (!text) throw UsageError(std::string(what) + ": expected a string (a char row vector)");
  std::string s(text);
  mxFree(text);
  return s;
}

mxArray* to_mx(const Eigen::MatrixXd& m) {
  mxArray* a = mxCreateDoubleMatrix(static_cast<mwSize>(m.rows()), static_cast<mwSize>(m.cols()), mxREAL);
  // Both column-major: one copy.
  if (m.size() > 0) std::memcpy(mxGetPr(a), m.data(), sizeof(double) * static_cast<size_t>(m.size()));
  return a;
}

mxArray* to_mx(double x) { return mxCreateDoubleScalar(x); }

mxArray* to_mx(const std::string& s) { return mxCreateString(s.c_str()); }

void StructBuilder::add(const char* name, mxArray* value) {
  names_.emplace_back(name);
  values_.push_back(value);
}

mxArray* StructBuilder::release() {
  std::vector<const char*> names;
  for (const std::string& n : names_) names.push_back(n.c_str());
  mxArray* s = mxCreateStructMatrix(1, 1, static_cast<int>(names.size()), names.data());
  for (size_t i = 0; i < values_.size(); ++i) mxSetFieldByNumber(s, 0, static_cast<int>(i), values_[i]);
  names_.clear();
  values_.clear();
  return s;
}

StructBuilder::~StructBuilder() {
  for (mxArray* v : values_) mxDestroyArray(v);
}

}  // namespace hummingbird::octave
