// Overrides of scene values, the command line's `--set KEY=VALUE` (repeatable) and any front end's:
// KEY in the sweep's key syntax (scene_keys.h), VALUE a YAML flow value. The scene file's text is
// edited as a YAML document, emitted and parsed again, so an override is exactly an edit of the file:
// the scene reader checks every value and suggests the nearest key for an unknown one. Every problem
// is an InputError whose file is the option ("--set") and whose key is the override's key.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace hummingbird {

// The option an override comes from, named in every message.
inline constexpr const char* kSetOption = "--set";

// "KEY=VALUE", split at the first '='. Throws InputError when there is no '=', no key, or the key is
// not a key path.
SceneOverride parse_override(const std::string& key_value);
// Each parsed; two that set one scene value (initial_state.theta[1] and theta_deg[1]) or one inside
// the other (initial_state.o and initial_state.o[2]) are refused.
std::vector<SceneOverride> parse_overrides(const std::vector<std::string>& key_values);
// The override among `overrides` that sets the scene value `canonical` names, a part of it, or a
// value it is part of; nullptr when none does.
const SceneOverride* overlapping(const std::vector<SceneOverride>& overrides, const std::string& canonical);

// The scene text with every override applied, in order (the text itself when there are none). The
// result is parsed once (with `path` in messages); a refusal names the option and the override it
// concerns. Throws InputError.
std::string apply_overrides(const std::string& yaml_text, const std::string& path,
                            const std::vector<SceneOverride>& overrides);
// load_scene with overrides: the file's own problems as load_scene reports them (with its lines),
// then the overrides; Scene::overrides holds them.
Scene load_scene(const std::string& path, const std::vector<SceneOverride>& overrides);

// [{"key": ..., "value": ...}] in order, as summary.json, compare.json and sweep.json record them.
nlohmann::json overrides_json(const std::vector<SceneOverride>& overrides);

}  // namespace hummingbird
