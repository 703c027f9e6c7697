// Scene key paths (scene_keys.h), the sweeps' and `--set`'s way of naming one scene value
// (initial_state.theta_deg[1], vehicle.inertia[2], plant.vehicle.mass_scale): parsing a path, its one
// canonical spelling, and setting it in a scene document (set_scene_key for a sweep's numbers,
// set_scene_value for any YAML value), which the flights' and the overridden scenes are built with.
#include "scene/scene_keys.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <stdexcept>

namespace hummingbird {

std::string shortest(double x) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, res.ptr);
}

namespace {

struct Segment {
  bool is_index = false;
  std::string name;
  long index = 0;
};

std::vector<Segment> parse_key(const std::string& key) {
  std::vector<Segment> out;
  size_t i = 0;
  const auto bad = [&](const std::string& why) {
    throw std::invalid_argument("'" + key + "' is not a key path (" + why +
                                "); expected names joined by '.' with list elements as [i], e.g. "
                                "initial_state.theta_deg[1]");
  };
  if (key.empty()) bad("it is empty");
  while (i < key.size()) {
    if (key[i] == '[') {
      const size_t close = key.find(']', i);
      if (close == std::string::npos || close == i + 1) bad("an unclosed or empty [");
      long v = 0;
      for (size_t j = i + 1; j < close; ++j) {
        if (!std::isdigit(static_cast<unsigned char>(key[j]))) bad("a list index is not a whole number");
        if (v > 100000) bad("a list index is too large");
        v = v * 10 + (key[j] - '0');
      }
      if (out.empty()) bad("it starts with a list index");
      out.push_back({true, "", v});
      i = close + 1;
      if (i < key.size() && key[i] == '.') {
        ++i;
        if (i == key.size()) bad("it ends with '.'");
      }
      continue;
    }
    size_t j = i;
    while (j < key.size() && (std::isalnum(static_cast<unsigned char>(key[j])) || key[j] == '_')) ++j;
    if (j == i) bad("an empty name or an unexpected character");
    out.push_back({false, key.substr(i, j - i), 0});
    i = j;
    if (i < key.size() && key[i] == '.') {
      ++i;
      if (i == key.size()) bad("it ends with '.'");
    } else if (i < key.size() && key[i] != '[') {
      bad("an unexpected character '" + std::string(1, key[i]) + "'");
    }
  }
  return out;
}

std::string join_path(const std::vector<Segment>& segs, size_t n) {
  std::string out;
  for (size_t k = 0; k < n; ++k)
    out += segs[k].is_index ? "[" + std::to_string(segs[k].index) + "]" : (k ? "." : "") + segs[k].name;
  return out;
}

// initial_state.theta_deg -> theta: a base that gives degrees is turned into radians, each element
// v as the double v * (pi/180), exactly what the scene reader makes of theta_deg. (The other way,
// radians to degrees and back, is not exact.)
void theta_to_radians(YAML::Node root) {
  const YAML::Node& croot = root;
  const YAML::Node given_init = croot["initial_state"];
  if (!given_init.IsDefined() || !given_init.IsMap()) return;  // A missing key is a zombie node: test first.
  YAML::Node init = root["initial_state"];
  const YAML::Node& cinit = init;
  const YAML::Node given = cinit["theta_deg"];
  if (!given.IsDefined() || !given.IsSequence() || given.size() != 3) return;
  YAML::Node converted(YAML::NodeType::Sequence);
  for (size_t k = 0; k < 3; ++k) {
    double v;
    if (!given[k].IsScalar() || !YAML::convert<double>::decode(given[k], v)) return;  // The scene says why.
    converted.push_back(shortest(v * (M_PI / 180)));
  }
  init.remove("theta_deg");
  init["theta"] = converted;
}

bool is_theta_element(const std::vector<Segment>& segs) {
  return segs.size() == 3 && !segs[0].is_index && segs[0].name == "initial_state" && !segs[1].is_index &&
         (segs[1].name == "theta" || segs[1].name == "theta_deg") && segs[2].is_index;
}

bool is_whole_theta(const std::vector<Segment>& segs) {
  return segs.size() == 2 && !segs[0].is_index && segs[0].name == "initial_state" && !segs[1].is_index &&
         (segs[1].name == "theta" || segs[1].name == "theta_deg");
}

}  // namespace

bool key_inside(const std::string& whole, const std::string& part) {
  return part.size() > whole.size() && part.compare(0, whole.size(), whole) == 0 &&
         (part[whole.size()] == '.' || part[whole.size()] == '[');
}

std::string canonical_key(const std::string& key) {
  std::vector<Segment> segs = parse_key(key);
  if (is_theta_element(segs) || is_whole_theta(segs)) segs[1].name = "theta";
  if (segs.size() == 3 && segs[0].name == "plant" && segs[1].name == "vehicle" && !segs[2].is_index)
    for (const char* q : {"mass", "kF", "kM"})
      if (segs[2].name == std::string(q) + "_scale") segs[2].name = q;
  return join_path(segs, segs.size());
}

namespace {

// segs[k].index must be an element of the list cur (which segs[0..k) name).
void check_element(const YAML::Node& cur, const std::vector<Segment>& segs, size_t k) {
  if (!cur.IsSequence()) throw std::invalid_argument(join_path(segs, k) + " is not a list in the base scene");
  if (segs[k].index >= static_cast<long>(cur.size()))
    throw std::invalid_argument(join_path(segs, k) + " has " + std::to_string(cur.size()) +
                                " elements in the base scene; there is no [" + std::to_string(segs[k].index) +
                                "]");
}

// The name segs[k] in the mapping cur, added when the base scene lacks it (or gives it empty): a
// list of three zeros where one of initial_state's lists is meant, else an empty mapping.
void add_if_missing(YAML::Node& cur, const std::vector<Segment>& segs, size_t k) {
  const Segment& s = segs[k];
  if (!cur.IsMap()) throw std::invalid_argument(join_path(segs, k) + " is not a mapping");
  const YAML::Node& ccur = cur;
  const YAML::Node found = ccur[s.name];
  if (found.IsDefined() && !found.IsNull()) return;
  if (!segs[k + 1].is_index) {
    cur[s.name] = YAML::Node(YAML::NodeType::Map);
    return;
  }
  const std::string here = join_path(segs, k + 1);
  static const char* const kZeroLists[] = {"initial_state.o", "initial_state.v", "initial_state.w",
                                           "initial_state.theta", "initial_state.theta_deg"};
  bool zero = false;
  for (const char* z : kZeroLists) zero = zero || here == z;
  if (!zero)
    throw std::invalid_argument("the base scene gives no list " + here +
                                "; give the whole list there, then vary its elements");
  YAML::Node list(YAML::NodeType::Sequence);
  for (int i = 0; i < 3; ++i) list.push_back("0");
  cur[s.name] = list;
}

// The node that holds the key's last segment: every segment before it walked from root, missing
// mappings and lists added on the way.
YAML::Node parent_of_leaf(YAML::Node root, const std::vector<Segment>& segs) {
  YAML::Node cur;
  cur.reset(root);
  for (size_t k = 0; k + 1 < segs.size(); ++k) {
    const Segment& s = segs[k];
    const YAML::Node& ccur = cur;
    if (!s.is_index) {
      add_if_missing(cur, segs, k);
      const YAML::Node child = ccur[s.name];
      cur.reset(child);
    } else {
      check_element(cur, segs, k);
      const YAML::Node child = ccur[static_cast<size_t>(s.index)];
      cur.reset(child);
    }
  }
  return cur;
}

// The text an element of initial_state.theta / theta_deg is set to, as radians: the base's theta_deg
// is turned into theta first, and a degree value into radians (segs then name theta).
std::string theta_text(YAML::Node root, std::vector<Segment>& segs, const std::string& value) {
  theta_to_radians(root);
  if (segs[1].name != "theta_deg") return value;
  double deg;
  if (!YAML::convert<double>::decode(YAML::Node(value), deg))
    throw std::invalid_argument("expected a number of degrees, got '" + value + "'");
  segs[1].name = "theta";
  return shortest(deg * (M_PI / 180));
}

}  // namespace

namespace {

// Sets the key's last segment to `value` in the document (a scalar: text, already in radians for an
// element of theta). scalar_only: a list or mapping there is refused (a sweep varies numbers).
void set_leaf(YAML::Node root, std::vector<Segment>& segs, const std::string& key, const YAML::Node& value,
              bool scalar_only) {
  if (!root.IsMap()) throw std::invalid_argument("the base scene is not a mapping");
  YAML::Node cur = parent_of_leaf(root, segs);
  const Segment& last = segs.back();
  const YAML::Node& ccur = cur;
  if (!last.is_index && !cur.IsMap())
    throw std::invalid_argument(join_path(segs, segs.size() - 1) + " is not a mapping");
  if (last.is_index) check_element(cur, segs, segs.size() - 1);
  const YAML::Node existing = last.is_index ? ccur[static_cast<size_t>(last.index)] : ccur[last.name];
  if (scalar_only && existing.IsDefined() && (existing.IsMap() || existing.IsSequence()))
    throw std::invalid_argument(
        key + " is a " + (existing.IsMap() ? "mapping" : "list") + ", not a number; vary one of its " +
        (existing.IsMap() ? "keys" : "elements") + (existing.IsSequence() ? " (" + key + "[0], ...)" : ""));
  if (!last.is_index)
    cur[last.name] = value;
  else
    cur[static_cast<size_t>(last.index)] = value;
}

}  // namespace

void set_scene_key(YAML::Node root, const std::string& key, const std::string& value) {
  std::vector<Segment> segs = parse_key(key);
  if (!root.IsMap()) throw std::invalid_argument("the base scene is not a mapping");
  const std::string text = is_theta_element(segs) ? theta_text(root, segs, value) : value;
  set_leaf(root, segs, key, YAML::Node(text), true);
}

void set_scene_value(YAML::Node root, const std::string& key, const std::string& yaml_value) {
  std::vector<Segment> segs = parse_key(key);
  if (!root.IsMap()) throw std::invalid_argument("the base scene is not a mapping");
  YAML::Node value;
  try {
    value = YAML::Load(yaml_value);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument("'" + yaml_value + "' is not a YAML value (" + e.msg +
                                "); expected a number, a word, or a flow list or mapping such as [1, 2, 3]");
  }
  if (value.IsNull() && yaml_value.find_first_not_of(" \t") == std::string::npos)
    throw std::invalid_argument("no value after '='; expected KEY=VALUE, e.g. simulation.duration=2");
  if (value.IsScalar() || value.IsNull()) {
    if (is_theta_element(segs)) value = YAML::Node(theta_text(root, segs, yaml_value));
    set_leaf(root, segs, key, value, false);
    return;
  }
  if (is_whole_theta(segs)) {  // theta and theta_deg are one value: the one given replaces the other.
    YAML::Node init = root["initial_state"];
    if (init.IsMap()) init.remove(segs[1].name == "theta" ? "theta_deg" : "theta");
  }
  set_leaf(root, segs, key, value, false);
}

}  // namespace hummingbird
