// What the sweep's pictures say about a sweep's axes: the base scene's own value of a key, how strongly
// success depends on an axis; and results.csv's rows split into fields. (An axis' label and unit are
// its key's quantity, scene/scene_quantities.h.)
#pragma once

#include <string>
#include <vector>

#include "sweep/sweep.h"

namespace hummingbird {

// How strongly success (0/1) depends on the values x of one axis: the larger of |r(x, success)| and
// |r(|x - mean x|, success)| (Pearson r), so an axis whose both ends fail (a symmetric region, as
// for an initial angle) counts as well as a one-sided one. 0 when either does not vary.
double sweep_influence(const std::vector<double>& x, const std::vector<bool>& success);

// The fields of one results.csv row (no quoting: results.csv holds none), a trailing empty one kept.
std::vector<std::string> split_csv_row(const std::string& line);

// The base scene's value of an axis key, when the key is one of the common ones (initial_state's
// o, v, w, theta, theta_deg elements; vehicle and plant.vehicle keys).
bool sweep_base_value(const Sweep& s, const std::string& key, double* out);

}  // namespace hummingbird
