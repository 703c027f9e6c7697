// Scene overrides (scene_overrides.h): `KEY=VALUE` parsed and checked against the others, then set in
// the scene's YAML document one by one (scene_keys.cc) and the edited document parsed once. A refusal
// by the scene reader is told as the override's: its lines would be those of the edited text, so the
// message names the option, the key, the value and what the reader expected instead.
#include "scene/scene_overrides.h"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <stdexcept>

#include "scene/scene_keys.h"
#include "scene/yaml_document.h"

namespace hummingbird {
namespace {

[[noreturn]] void refuse(const std::string& key, const std::string& why) {
  throw InputError(kSetOption, key, 0, 0, why);
}

// The override a refusal of the edited scene (at scene key `key`) is about: the one setting that
// value or a part of it; else the last one, which made the scene what it is.
const SceneOverride& blamed(const std::vector<SceneOverride>& overrides, const std::string& key) {
  try {
    if (!key.empty())
      if (const SceneOverride* o = overlapping(overrides, canonical_key(key))) return *o;
  } catch (const std::invalid_argument&) {
    // A key the reader names that is no key path (an element of a list of mappings): no match.
  }
  return overrides.back();
}

// A warning without its "file:line:" part, which would point into the edited text.
std::string unplaced(const std::string& warning, const std::string& path) {
  if (warning.compare(0, path.size(), path) != 0) return warning;
  size_t i = path.size();
  while (i < warning.size() && (warning[i] == ':' || std::isdigit(static_cast<unsigned char>(warning[i])))) ++i;
  return warning.substr(i < warning.size() && warning[i] == ' ' ? i + 1 : i);
}

}  // namespace

SceneOverride parse_override(const std::string& key_value) {
  const size_t eq = key_value.find('=');
  if (eq == std::string::npos)
    refuse(key_value, "expected KEY=VALUE (e.g. --set simulation.duration=2), got no '='");
  SceneOverride o;
  o.key = key_value.substr(0, eq);
  o.value = key_value.substr(eq + 1);
  if (o.key.empty()) refuse(key_value, "expected KEY=VALUE (e.g. --set simulation.duration=2), got no key");
  try {
    o.canonical = canonical_key(o.key);
  } catch (const std::invalid_argument& e) {
    refuse(o.key, e.what());
  }
  if (o.value.find_first_not_of(" \t") == std::string::npos)
    refuse(o.key, "no value after '='; expected KEY=VALUE, e.g. " + o.key + "=2");
  return o;
}

const SceneOverride* overlapping(const std::vector<SceneOverride>& overrides, const std::string& canonical) {
  for (const SceneOverride& o : overrides)
    if (o.canonical == canonical || key_inside(o.canonical, canonical) || key_inside(canonical, o.canonical))
      return &o;
  return nullptr;
}

std::vector<SceneOverride> parse_overrides(const std::vector<std::string>& key_values) {
  std::vector<SceneOverride> out;
  for (const std::string& kv : key_values) {
    SceneOverride o = parse_override(kv);
    if (const SceneOverride* other = overlapping(out, o.canonical)) {
      const std::string first = "--set " + other->key + "=" + other->value;
      if (other->canonical == o.canonical)
        refuse(o.key, "sets the same scene value as " + first +
                          (other->key == o.key ? "" : " (both mean " + o.canonical + ")") + "; set each value once");
      refuse(o.key, "and " + first + " set parts of one scene value; set only one of them");
    }
    out.push_back(std::move(o));
  }
  return out;
}

std::string apply_overrides(const std::string& yaml_text, const std::string& path,
                            const std::vector<SceneOverride>& overrides) {
  if (overrides.empty()) return yaml_text;
  YAML::Node doc = load_yaml_document(yaml_text, path, "scene file");
  if (doc.IsNull()) doc = YAML::Node(YAML::NodeType::Map);
  for (const SceneOverride& o : overrides) {
    try {
      set_scene_value(doc, o.key, o.value);
    } catch (const std::invalid_argument& e) {
      refuse(o.key, e.what());
    } catch (const YAML::Exception& e) {
      refuse(o.key, e.msg);
    }
  }
  YAML::Emitter out;
  out << doc;
  const std::string edited = out.c_str();
  try {
    parse_scene(edited, path);
  } catch (const InputError& e) {
    const SceneOverride& o = blamed(overrides, e.key());
    const std::string where = e.key().empty() || e.key() == o.key ? "" : e.key() + ": ";
    refuse(o.key, "'" + o.value + "' is refused by the scene " + path + ": " + where + e.expected());
  }
  return edited;
}

Scene load_scene(const std::string& path, const std::vector<SceneOverride>& overrides) {
  if (overrides.empty()) return load_scene(path);
  const std::string text = read_yaml_file(path, "scene file");
  const Scene plain = parse_scene(text, path);  // The file's own problems, at their lines.
  Scene s = parse_scene(apply_overrides(text, path, overrides), path);
  // The file's own warnings that still hold keep their lines; one the overrides brought is theirs.
  std::vector<std::string> warnings;
  for (const std::string& w : s.warnings) {
    std::string said = std::string(kSetOption) + ": " + unplaced(w, path);
    for (const std::string& p : plain.warnings)
      if (unplaced(p, path) == unplaced(w, path)) said = p;
    warnings.push_back(said);
  }
  s.warnings = warnings;
  s.overrides = overrides;
  s.controller.plugin = plugin_relative_to(s.controller.plugin, path);
  return s;
}

nlohmann::json overrides_json(const std::vector<SceneOverride>& overrides) {
  nlohmann::json j = nlohmann::json::array();
  for (const SceneOverride& o : overrides) j.push_back({{"key", o.key}, {"value", o.value}});
  return j;
}

}  // namespace hummingbird
