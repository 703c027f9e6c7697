// The checks every YAML input file gets before any key is read (see yaml_document.h): the file read
// within kMaxSceneBytes (directories and devices refused unread), then the document bounded twice:
// pass 1 on the parser's events before any tree is built, pass 2 over the loaded tree with every
// alias followed, refusing duplicate and non-text keys at any depth.
#include "scene/yaml_document.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/eventhandler.h>

#include <cerrno>
#include <cstring>
#include <sstream>
#include <unordered_map>
#include <vector>

#include "scene/scene.h"
#include "scene/yaml_reader.h"

namespace hummingbird {
namespace {

// Pass 1, on the parser's events before any tree is built: at most kMaxYamlNodes nodes (aliases once
// each here) and kMaxYamlDepth levels, so the tree YAML::Load builds next is of bounded size.
class EventBounds : public YAML::EventHandler {
 public:
  struct Exceeded {
    YAML::Mark mark;
    std::string what;
  };
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { node(m); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { node(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t, const std::string&) override {
    node(m);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    open(m);
  }
  void OnSequenceEnd() override { --depth_; }
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    open(m);
  }
  void OnMapEnd() override { --depth_; }

 private:
  void node(const YAML::Mark& m) {
    if (++nodes_ > kMaxYamlNodes)
      throw Exceeded{m, "the document has more than " + std::to_string(kMaxYamlNodes) +
                            " YAML nodes (keys, values and list items; the most a scene may have)"};
  }
  void open(const YAML::Mark& m) {
    node(m);
    if (++depth_ > kMaxYamlDepth)
      throw Exceeded{m, "the document nests mappings and lists more than " + std::to_string(kMaxYamlDepth) +
                            " levels deep (the most a scene may have)"};
  }
  long nodes_ = 0;
  int depth_ = 0;
};

// Pass 2, over the loaded tree, following every alias each time it is reached, as the scene readers
// and the JSON conversion of controller.config do: at most kMaxYamlNodes nodes, kMaxYamlDepth levels
// and kMaxYamlExpandedBytes of text, so a "billion laughs" tree of aliases (or an alias inside its own
// anchor, a cycle) is refused before anything is expanded. Also refuses, in every mapping at any
// depth, a key that is not plain text and a key given twice (YAML forbids it; yaml-cpp would keep
// both, and the scene would read the first, controller.config the last).
class DocumentBounds {
 public:
  explicit DocumentBounds(const std::string& file) : file_(file) {}

  void check(const YAML::Node& root) { walk(root, 0); }

 private:
  static constexpr const char* kAliasHint =
      "; YAML aliases (*name), each counted every time it is used, may be the cause";

  [[noreturn]] void fail(const YAML::Node& at, const std::string& msg) const {
    int line = 0, col = 0;
    if (at.Mark().line >= 0) {
      line = at.Mark().line + 1;
      col = at.Mark().column + 1;
    }
    throw InputError(file_, path(), line, col, msg);
  }

  std::string path() const {
    std::string out;
    for (const auto& p : path_) out += (out.empty() || p[0] == '[' ? "" : ".") + p;
    return out;
  }

  void count(const YAML::Node& n) {
    if (++nodes_ > kMaxYamlNodes)
      fail(n, "the document has more than " + std::to_string(kMaxYamlNodes) +
                  " YAML nodes (keys, values and list items) when expanded here" + kAliasHint);
    if (n.IsScalar() && (bytes_ += static_cast<long>(n.Scalar().size())) > kMaxYamlExpandedBytes)
      fail(n, "the document's text is longer than " + std::to_string(kMaxYamlExpandedBytes) +
                  " bytes when expanded here" + kAliasHint);
  }

  void walk(const YAML::Node& n, int depth) {
    count(n);
    if (depth > kMaxYamlDepth)
      fail(n, "the document nests mappings and lists more than " + std::to_string(kMaxYamlDepth) +
                  " levels deep when expanded here" + kAliasHint +
                  " (an alias inside its own anchor never ends)");
    if (n.IsSequence()) {
      size_t i = 0;
      for (const auto& e : n) {
        path_.push_back("[" + std::to_string(i++) + "]");
        walk(e, depth + 1);
        path_.pop_back();
      }
    } else if (n.IsMap()) {
      std::unordered_map<std::string, int> first_line;
      for (const auto& kv : n) {
        const YAML::Node& key = kv.first;
        count(key);
        if (!key.IsScalar())
          fail(key, key.IsNull()
                        ? "expected a text key, got an empty or null one (quote it, 'null', if the "
                          "word is meant)"
                        : "expected a text key, got a " + std::string(key.IsMap() ? "mapping" : "list") +
                              " (a '?' complex key)");
        path_.push_back(key.Scalar());
        const auto [it, inserted] = first_line.emplace(key.Scalar(), key.Mark().line + 1);
        if (!inserted)
          fail(key, "duplicate key '" + shown_text(key.Scalar()) + "' (first at line " +
                        std::to_string(it->second) + ")");
        walk(kv.second, depth + 1);
        path_.pop_back();
      }
    }
  }

  const std::string& file_;
  std::vector<std::string> path_;
  long nodes_ = 0;
  long bytes_ = 0;
};

}  // namespace

YAML::Node load_yaml_document(const std::string& text, const std::string& path, const std::string& noun) {
  if (text.size() > static_cast<size_t>(kMaxSceneBytes))
    throw InputError(path, "", 0, 0,
                     "the " + noun + " is " + std::to_string(text.size()) + " bytes, more than the " +
                         std::to_string(kMaxSceneBytes) + " (1 MiB) a " + noun + " may have");
  YAML::Node loaded;
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    EventBounds bounds;
    parser.HandleNextDocument(bounds);
    YAML::Mark second;
    struct SecondDocument : EventBounds {
      YAML::Mark* start;
      explicit SecondDocument(YAML::Mark* s) : start(s) {}
      void OnDocumentStart(const YAML::Mark& m) override { *start = m; }
    } next(&second);
    if (parser.HandleNextDocument(next))
      throw InputError(path, "", second.line + 1, second.column + 1,
                       "a second YAML document starts here; a " + noun + " holds one document");
    loaded = YAML::Load(text);
  } catch (const EventBounds::Exceeded& e) {
    throw InputError(path, "", e.mark.line + 1, e.mark.column + 1, e.what);
  } catch (const YAML::Exception& e) {
    throw InputError(path, "", e.mark.line + 1, e.mark.column + 1, "YAML syntax error: " + e.msg);
  }
  if (!loaded.IsNull()) DocumentBounds(path).check(loaded);
  return loaded;
}

std::string read_input_file(const std::string& path, const std::string& noun, const std::string& format,
                            long max_bytes) {
  const std::string cap_text = std::to_string(max_bytes) + " bytes (" + std::to_string(max_bytes >> 20) + " MiB)";
  // Look before opening: opening a device can block or have effects, and reading /dev/zero never ends.
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    const int err = errno;
    throw InputError(
        path, "", 0, 0,
        "cannot open the " + noun + (err == ENOENT ? " (does it exist?)" : "") + ": " + std::strerror(err));
  }
  if (S_ISDIR(st.st_mode)) throw InputError(path, "", 0, 0, "is a directory, expected a " + noun + " (" + format + ")");
  if (!S_ISREG(st.st_mode) && !S_ISFIFO(st.st_mode))
    throw InputError(path, "", 0, 0,
                     std::string("is not a regular file (a ") +
                         (S_ISCHR(st.st_mode)    ? "character device"
                          : S_ISBLK(st.st_mode)  ? "block device"
                          : S_ISSOCK(st.st_mode) ? "socket"
                                                 : "special file") +
                         "), expected a " + noun + " (" + format + ")");
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    throw InputError(
        path, "", 0, 0,
        "cannot open the " + noun + (err == ENOENT ? " (does it exist?)" : "") + ": " + std::strerror(err));
  }
  // Read at most one byte more than the cap: enough to tell that a file (or a FIFO) is too large.
  std::string text;
  char buf[65536];
  int err = 0;
  while (text.size() <= static_cast<size_t>(max_bytes)) {
    const ssize_t got = ::read(fd, buf, sizeof buf);
    // EINTR: a stop request's handler ran (installed without SA_RESTART for this): a FIFO that never
    // ends must not hold the stop; the caller, seeing the stop request, reports it instead.
    if (got < 0) err = errno;
    if (got <= 0) break;
    text.append(buf, static_cast<size_t>(got));
  }
  ::close(fd);
  if (err != 0) throw InputError(path, "", 0, 0, "cannot read the " + noun + ": " + std::strerror(err));
  if (text.size() > static_cast<size_t>(max_bytes))
    throw InputError(path, "", 0, 0, "the " + noun + " is larger than " + cap_text + ", the most a " + noun + " may have");
  return text;
}

std::string read_yaml_file(const std::string& path, const std::string& noun) {
  return read_input_file(path, noun, "YAML", kMaxSceneBytes);
}

}  // namespace hummingbird
