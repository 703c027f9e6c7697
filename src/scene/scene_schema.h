// The scene file's schema in one place: every mapping a scene file may hold and the keys it allows.
// The readers (scene.cc, scene_sections.cc, vehicle_reader.cc, reference_reader.cc) refuse any other
// key with these lists, and the command line's shell completion lists the key paths for `--set` from
// them, so the two cannot disagree.
#pragma once

#include <string>
#include <vector>

namespace hummingbird {

// The keys the mapping at `path` allows ("" the top level, "simulation", "vehicle.rotors[]" any
// rotor, "reference.circle"). Throws std::logic_error for a path that is not in the schema.
const std::vector<std::string>& scene_keys(const std::string& path);

// Every key path of the schema, parents before their keys (name, vehicle, vehicle.mass, ...);
// vehicle.rotors[] appears as vehicle.rotors[0].position and so on. controller.config's keys are the
// plugin's, not the schema's, and are not listed.
std::vector<std::string> scene_key_paths();

}  // namespace hummingbird
