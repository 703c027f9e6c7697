// The checks every YAML input file of Hummingbird gets before any key is read (scenes, sweep files):
// reading it within kMaxSceneBytes (directories and devices refused unread), one document only, the
// node, depth and expanded-size caps (aliases counted each time they are used), and no duplicate or
// non-text keys at any depth. `noun` names the kind of file in messages ("scene", "sweep file").
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

#include "scene/scene_error.h"

namespace hummingbird {

// The file's text. Throws InputError naming the file: missing, unreadable, a directory or device,
// larger than kMaxSceneBytes.
std::string read_yaml_file(const std::string& path, const std::string& noun);
// The same for any input file of `format` ("YAML", "CSV", named in messages) up to max_bytes.
std::string read_input_file(const std::string& path, const std::string& noun, const std::string& format,
                            long max_bytes);
// The one document of text, checked as above. Throws InputError naming file, line, column and key.
// An empty document is returned as a null node (the caller says what it expected).
YAML::Node load_yaml_document(const std::string& text, const std::string& path, const std::string& noun);
// What is wrong with a name that names an output folder output/<name>, or "" when it is fine.
std::string output_name_problem(const std::string& name);

}  // namespace hummingbird
