// The API's scenes: a scene file read once, edited key by key with the sweep's key syntax (any YAML
// value, as --set takes it; each edit kept in Scene::overrides), checked again after every edit; and the shipped files found from the library's own folder.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "host/home.h"
#include "hummingbird/api.h"
#include "scene/yaml_document.h"
#include "sweep/sweep.h"

namespace hummingbird::api {
namespace fs = std::filesystem;

std::string home() { return library_dir(); }

std::string shipped(const std::string& path) {
  std::error_code ec;
  if (path.empty() || path[0] == '/' || fs::exists(path, ec)) return path;
  const fs::path installed = fs::path(installed_data_dir(home())) / path;
  if (fs::is_regular_file(installed, ec)) return installed.lexically_normal().string();
  // A library of the build tree: the source tree's scenes/ and sweeps/.
  if (shipped_root() != home() || fs::equivalent(home(), HB_BUILD_DIR, ec)) {
    const fs::path source = fs::path(HB_SOURCE_DIR) / path;
    if (fs::is_regular_file(source, ec)) return source.lexically_normal().string();
  }
  return path;
}

SceneFile SceneFile::load(const std::string& path) { return parse(read_yaml_file(path, "scene file"), path); }

SceneFile SceneFile::parse(const std::string& yaml_text, const std::string& path) {
  SceneFile f;
  f.path_ = path;
  f.text_ = yaml_text;
  f.scene_ = parse_scene(yaml_text, path);
  f.scene_.controller.plugin = plugin_relative_to(f.scene_.controller.plugin, path);
  return f;
}

void SceneFile::set(const std::string& key, const std::string& yaml_value) {
  YAML::Node doc = YAML::Load(text_);
  std::string canonical;
  try {
    canonical = canonical_key(key);
    set_scene_value(doc, key, yaml_value);
  } catch (const std::invalid_argument& e) {
    throw InputError(path_, key, 0, 0, e.what());
  }
  YAML::Emitter out;
  out << doc;
  SceneFile edited = parse(out.c_str(), path_);  // Throws InputError; *this is unchanged then.
  // The edits so far, as summary.json records them: a later edit of a value replaces the earlier one.
  std::vector<SceneOverride>& done = edited.scene_.overrides;
  done = scene_.overrides;
  done.erase(std::remove_if(done.begin(), done.end(),
                            [&](const SceneOverride& o) {
                              return o.canonical == canonical || key_inside(canonical, o.canonical);
                            }),
             done.end());
  done.push_back({key, yaml_value, canonical});
  *this = std::move(edited);
}

void SceneFile::set(const std::string& key, double value) {
  if (!std::isfinite(value)) throw InputError(path_, key, 0, 0, "expected a finite number");
  set(key, shortest(value));
}

std::string SceneFile::yaml() const { return text_; }

}  // namespace hummingbird::api
