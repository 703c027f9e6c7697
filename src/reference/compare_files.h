// What a comparison leaves in a folder: compare.csv (t, both states, the four errors, a whole row
// at a time) and compare.json's content (mode, tolerance, verdict, the four maxima and their times).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "reference/comparator.h"

namespace hummingbird {

nlohmann::json compare_json(const CompareResult& c, const Scene& scene, const std::string& controller);
// Throws OutputError.
void write_compare_csv(const std::string& path, const CompareResult& c);

}  // namespace hummingbird
