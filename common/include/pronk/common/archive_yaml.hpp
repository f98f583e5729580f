// The YAML archives of the config field lists (pronk/common/archive.hpp):
//   YamlReader  strict reading: unknown key, missing required key, wrong type, out of range ->
//               pronk::ConfigError naming the full key path, e.g.
//               "config error: solver.max_iter: expected an integer in [1, 100000], got 0"
//   YamlWriter  the resolved config (every field, in field-list order); read(write(c)) == c
//               exactly (numbers are written in the shortest text that reads back to the same
//               double, scaled fields included)
//   overrides   `--set a.b.c=value` / `a.b[i]=value`: set on the resolved tree and read back
//               through the same strict reader, so every range and type check applies
#pragma once

#include <yaml-cpp/yaml.h>

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "pronk/common/archive.hpp"
#include "pronk/common/config.hpp"

namespace pronk::cfg {

namespace detail {
void read(const YAML::Node& n, const std::string& path, double& v, const Spec& s);
void read(const YAML::Node& n, const std::string& path, int& v, const Spec& s);
void read(const YAML::Node& n, const std::string& path, std::uint32_t& v, const Spec& s);
void read(const YAML::Node& n, const std::string& path, bool& v, const Spec& s);
void read(const YAML::Node& n, const std::string& path, std::string& v, const Spec& s);
void read(const YAML::Node& n, const std::string& path, std::vector<double>& v, const Spec& s);
void read(const YAML::Node& n, const std::string& path, std::vector<int>& v, const Spec& s);
/// Checks `n` is a list of `size` entries.
void expectList(const YAML::Node& n, const std::string& path, std::size_t size);
std::string readChoiceName(const YAML::Node& n, const std::string& path);
[[noreturn]] void badChoice(const std::string& path, const std::string& got,
                            const std::vector<std::string>& names);

YAML::Node write(double v, const Spec& s);
YAML::Node write(int v, const Spec& s);
YAML::Node write(std::uint32_t v, const Spec& s);
YAML::Node write(bool v, const Spec& s);
YAML::Node write(const std::string& v, const Spec& s);
YAML::Node write(const std::vector<double>& v, const Spec& s);
YAML::Node write(const std::vector<int>& v, const Spec& s);
YAML::Node flowList();
void checkNumber(const std::string& path, double stored, const Spec& s);
void checkInteger(const std::string& path, long long v, const Spec& s);
}  // namespace detail

/// Shortest text of `stored / scale` that reads back (times scale) to exactly `stored`.
std::string exactNumber(double stored, double scale = 1.0);

class YamlReader : public ArchiveBase<YamlReader> {
 public:
  static constexpr bool kReading = true;
  /// `node` must be a mapping (null = empty); `path` prefixes every key in messages.
  YamlReader(const YAML::Node& node, std::string path);

  template <class T>
  void field(const char* key, T& v, const Spec& s = {}) {
    if (auto n = take(key, s)) readValue(*n, keyPath(key), v, s);
  }
  template <class E>
  void choice(const char* key, E& v, Choices<E> choices, const Spec& s = {}) {
    auto n = take(key, s);
    if (!n) return;
    const std::string got = detail::readChoiceName(*n, keyPath(key));
    std::vector<std::string> names;
    for (const auto& [name, value] : choices) {
      if (got == name) {
        v = value;
        return;
      }
      names.push_back(name);
    }
    detail::badChoice(keyPath(key), got, names);
  }
  void interval(const char* key, double& lo, double& hi, const Spec& s = {});
  void numbered(const char* key, const char* prefix, std::vector<std::string>& v, int min, int max,
                const Spec& s = {});
  template <class F>
  void group(const char* key, F&& visit, const Spec& s = {}) {
    auto n = take(key, s);
    if (!n) return;
    YamlReader sub(*n, keyPath(key));
    visit(sub);
    sub.finish();
  }
  /// A mapping name -> item: each entry replaces the item of that name (or is appended), read
  /// from a default-constructed T whose `name` member is the key.
  template <class T, class F>
  void namedMap(const char* key, std::vector<T>& items, std::string T::*name, F&& visit,
                const Spec& s = {}) {
    auto n = take(key, s);
    if (!n) return;
    YamlReader sub(*n, keyPath(key));
    for (const std::string& k : sub.keys()) {
      T item{};
      item.*name = k;
      sub.group(k.c_str(), [&](auto& g) { visit(g, item); });
      bool replaced = false;
      for (T& existing : items) {
        if (existing.*name == k) {
          existing = item;
          replaced = true;
        }
      }
      if (!replaced) items.push_back(item);
    }
    sub.finish();
  }

  /// Throws ConfigError naming every key nobody read.
  void finish() const;
  std::string keyPath(const std::string& key) const;
  std::vector<std::string> keys() const;

 private:
  std::optional<YAML::Node> take(const std::string& key, const Spec& s);
  template <class T>
  static void readValue(const YAML::Node& n, const std::string& path, T& v, const Spec& s) {
    detail::read(n, path, v, s);
  }
  template <std::size_t N>
  static void readValue(const YAML::Node& n, const std::string& path, std::array<double, N>& v,
                        const Spec& s) {
    detail::expectList(n, path, N);
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i)
      detail::read(n[i], path + "[" + std::to_string(i) + "]", out[i], s);
    v = out;
  }

  YAML::Node node_;
  std::string path_;
  std::set<std::string> consumed_;
};

class YamlWriter : public ArchiveBase<YamlWriter> {
 public:
  static constexpr bool kReading = false;
  /// Writes into the mapping `node` (shares it).
  explicit YamlWriter(YAML::Node node) : node_(node) {}

  template <class T>
  void field(const char* key, const T& v, const Spec& s = {}) {
    node_[key] = writeValue(v, s);
  }
  template <class E>
  void choice(const char* key, const E& v, Choices<E> choices, const Spec& = {}) {
    for (const auto& [name, value] : choices) {
      if (value == v) {
        node_[key] = std::string(name);
        return;
      }
    }
    throw ConfigError(std::string(key) + ": value has no name in the field list");
  }
  void interval(const char* key, const double& lo, const double& hi, const Spec& s = {});
  void numbered(const char* key, const char* prefix, const std::vector<std::string>& v, int, int,
                const Spec& = {});
  template <class F>
  void group(const char* key, F&& visit, const Spec& = {}) {
    YAML::Node sub(YAML::NodeType::Map);
    YamlWriter w(sub);
    visit(w);
    node_[key] = sub;
  }

 private:
  template <class T>
  static YAML::Node writeValue(const T& v, const Spec& s) {
    return detail::write(v, s);
  }
  template <std::size_t N>
  static YAML::Node writeValue(const std::array<double, N>& v, const Spec& s) {
    YAML::Node list = detail::flowList();
    for (double x : v) list.push_back(detail::write(x, s));
    return list;
  }

  YAML::Node node_;
};

/// Archive that checks the values of a config built in code against the field list's ranges
/// (the one allowed range per quantity; the reader applies the same check to files).
class RangeChecker : public ArchiveBase<RangeChecker> {
 public:
  static constexpr bool kReading = false;
  explicit RangeChecker(std::string path = "") : path_(std::move(path)) {}
  template <class T>
  void field(const char* key, const T& v, const Spec& s = {}) {
    if constexpr (std::is_same_v<T, double>) {
      detail::checkNumber(keyPath(key), v, s);
    } else if constexpr (std::is_same_v<T, int> || std::is_same_v<T, std::uint32_t>) {
      detail::checkInteger(keyPath(key), static_cast<long long>(v), s);
    } else if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, std::string>) {
    } else {
      for (std::size_t i = 0; i < v.size(); ++i) {
        const std::string p = keyPath(key) + "[" + std::to_string(i) + "]";
        if constexpr (std::is_same_v<typename T::value_type, int>)
          detail::checkInteger(p, v[i], s);
        else
          detail::checkNumber(p, v[i], s);
      }
    }
  }
  template <class E>
  void choice(const char*, const E&, Choices<E>, const Spec& = {}) {}
  void interval(const char* key, double lo, double hi, const Spec& s = {}) {
    detail::checkNumber(keyPath(key) + "[0]", lo, s);
    detail::checkNumber(keyPath(key) + "[1]", hi, s);
    if (lo > hi) throw ConfigError(keyPath(key) + ": lower bound exceeds upper bound");
  }
  void numbered(const char*, const char*, const std::vector<std::string>&, int, int,
                const Spec& = {}) {}
  template <class F>
  void group(const char* key, F&& visit, const Spec& = {}) {
    RangeChecker sub(keyPath(key));
    visit(sub);
  }

 private:
  std::string keyPath(const std::string& key) const { return joinKey(path_, key); }
  std::string path_;
};

/// Throws ConfigError naming the first field of `obj` outside its range.
template <class T>
void checkRanges(T obj) {
  RangeChecker c;
  obj.serialize(c);
}

/// Reads `root` strictly into `obj` (absent optional keys keep obj's values).
template <class T>
void readYaml(const YAML::Node& root, T& obj, const std::string& path = "") {
  YamlReader r(root, path);
  obj.serialize(r);
  r.finish();
}

/// The resolved tree of `obj` (every field).
template <class T>
YAML::Node toYaml(T obj) {
  YAML::Node n(YAML::NodeType::Map);
  YamlWriter w(n);
  obj.serialize(w);
  return n;
}

/// YAML text of a tree (block mappings, flow lists).
std::string emit(const YAML::Node& tree);

template <class T>
std::string toYamlText(const T& obj) {
  return emit(toYaml(obj));
}

/// YAML text of a tree on one line (flow style).
std::string emitFlow(const YAML::Node& tree);

/// `obj`'s resolved config on one line, e.g. "{rtf: 1, rate_hz: 500}" for a comment.
template <class T>
std::string flowText(const T& obj) {
  return emitFlow(toYaml(obj));
}

/// Loads a YAML file / text; ConfigError naming the file (or `origin`) on errors.
YAML::Node loadYamlFile(const std::string& filename);
YAML::Node parseYamlText(const std::string& text, const std::string& origin);

/// Applies one `a.b.c=value` (or `a.b[i]=value`) to a resolved tree: the key path must exist
/// (ConfigError naming it and the keys that do), the value is YAML (a scalar or a list).
void setKey(YAML::Node& tree, const std::string& assignment);

/// Applies `--set` assignments to `obj` through its field list: every value is read back by
/// the strict reader (ConfigError naming the key path). The caller validates afterwards.
template <class T>
void applyOverrides(T& obj, const std::vector<std::string>& sets, const std::string& path = "") {
  if (sets.empty()) return;
  YAML::Node tree = toYaml(obj);
  for (const std::string& s : sets) setKey(tree, s);
  T out = obj;
  readYaml(tree, out, path);
  obj = std::move(out);
}

/// Writes `text` to `file` (std::runtime_error naming it on failure).
void writeTextFile(const std::string& file, const std::string& text);
/// Writes `text` to stdout and flushes it.
void writeStdout(const std::string& text);

/// "resolved from F with --set a=1 --set b=2" for the header of a resolved file.
std::string provenance(const std::string& source, const std::vector<std::string>& sets);

/// `comment` as YAML comment lines: "# " before each of its lines.
std::string commentLines(const std::string& comment);

/// `obj`'s resolved config after the comment header `comment`: valid YAML that the same strict
/// loader reads back. What writeResolved writes and printResolved prints (--print-config).
template <class T>
std::string resolvedText(const T& obj, const std::string& comment) {
  return commentLines(comment) + toYamlText(obj) + "\n";
}

/// Writes resolvedText(obj, comment) to `file`. Throws std::runtime_error when the file cannot
/// be written.
template <class T>
void writeResolved(const std::string& file, const T& obj, const std::string& comment) {
  writeTextFile(file, resolvedText(obj, comment));
}

/// `--print-config` of a node (pronk::cli::addPrintConfigFlag): resolvedText(obj, comment) on
/// stdout, e.g. with comment = provenance(file, sets).
template <class T>
void printResolved(const T& obj, const std::string& comment) {
  writeStdout(resolvedText(obj, comment));
}

/// Splits `--set` assignments by the first key: those starting with `prefix` (e.g. "sim.") go to
/// `with` (prefix removed), the others to `without`.
inline void splitSets(const std::vector<std::string>& sets, const std::string& prefix,
                      std::vector<std::string>& without, std::vector<std::string>& with) {
  for (const std::string& s : sets) {
    if (s.compare(0, prefix.size(), prefix) == 0)
      with.push_back(s.substr(prefix.size()));
    else
      without.push_back(s);
  }
}

}  // namespace pronk::cfg
