#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "pronk/common/archive_yaml.hpp"

namespace pronk::cfg {
namespace {

// Shortest text that reads back to exactly v: plain decimals for 1e-4 <= |v| < 1e15
// ("100000", "0.0025"), exponent form outside ("1e-08").
std::string shortest(double v) {
  char buf[400];
  const double a = std::fabs(v);
  const bool plain = v == 0.0 || (a >= 1e-4 && a < 1e15);
  auto r = std::to_chars(buf, buf + sizeof buf, v,
                         plain ? std::chars_format::fixed : std::chars_format::general);
  return std::string(buf, r.ptr);
}

double parseNumber(const std::string& s) {
  double v = 0.0;
  std::from_chars(s.data(), s.data() + s.size(), v);
  return v;
}

bool inRange(double v, const Range& r) { return v >= r.lo && v <= r.hi; }

std::string rangeClause(const Range& r) {
  const std::string d = describeRange(r);
  if (d.empty()) return "";
  return (d[0] == '>' || d[0] == '<') ? " " + d : " in " + d;
}

[[noreturn]] void fail(const std::string& path, const std::string& why) {
  throw ConfigError(path + ": " + why);
}

std::string got(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "nothing";
}

long long readInteger(const YAML::Node& n, const std::string& path, const Spec& s) {
  long long v = 0;
  bool ok = n.IsScalar();
  if (ok) {
    try {
      v = n.as<long long>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  if (!ok) fail(path, "expected an integer" + rangeClause(s.range) + ", got " + got(n));
  if (!inRange(static_cast<double>(v), s.range))
    fail(path, "expected an integer" + rangeClause(s.range) + ", got " + std::to_string(v));
  return v;
}

}  // namespace

std::string describeRange(const Range& r) {
  const double inf = std::numeric_limits<double>::infinity();
  const bool open_zero = r.lo == std::numeric_limits<double>::min();
  if (r.lo == -inf && r.hi == inf) return "";
  if (r.hi == inf) return open_zero ? "> 0" : ">= " + shortest(r.lo);
  if (r.lo == -inf) return "<= " + shortest(r.hi);
  if (open_zero) return "(0, " + shortest(r.hi) + "]";
  return "[" + shortest(r.lo) + ", " + shortest(r.hi) + "]";
}

std::string exactNumber(double stored, double scale) {
  if (scale == 1.0) return shortest(stored);
  // The file holds stored / scale; pick the shortest text whose value x scale is exactly
  // `stored` (the reader multiplies the same way), trying the neighbours of the quotient.
  const double q = stored / scale;
  for (int p = 1; p <= 17; ++p) {
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof buf, q, std::chars_format::general, p);
    const double x = parseNumber(std::string(buf, r.ptr));
    if (x * scale == stored) return shortest(x);
  }
  double d = q;
  for (int step = 0; step < 64; ++step) {
    const std::string s = shortest(d);
    if (parseNumber(s) * scale == stored) return s;
    d = std::nextafter(d, (d * scale < stored) == (scale > 0)
                              ? std::numeric_limits<double>::max()
                              : -std::numeric_limits<double>::max());
  }
  return shortest(stored / scale);  // no exact text (not expected): nearest
}

namespace detail {

void read(const YAML::Node& n, const std::string& path, double& v, const Spec& s) {
  double x = 0.0;
  bool ok = n.IsScalar();
  if (ok) {
    try {
      x = n.as<double>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  if (!ok) fail(path, "expected a number" + rangeClause(s.range) + ", got " + got(n));
  if (!std::isfinite(x))
    fail(path, "expected a finite number" + rangeClause(s.range) + ", got " + n.Scalar());
  if (!inRange(x, s.range))
    fail(path, "expected a number" + rangeClause(s.range) + ", got " + shortest(x));
  v = s.scale == 1.0 ? x : x * s.scale;
}

void read(const YAML::Node& n, const std::string& path, int& v, const Spec& s) {
  Spec c = s;
  c.range.lo = std::max(c.range.lo, double(std::numeric_limits<int>::min()));
  c.range.hi = std::min(c.range.hi, double(std::numeric_limits<int>::max()));
  v = static_cast<int>(readInteger(n, path, c));
}

void read(const YAML::Node& n, const std::string& path, std::uint32_t& v, const Spec& s) {
  Spec c = s;
  c.range.lo = std::max(c.range.lo, 0.0);
  c.range.hi = std::min(c.range.hi, double(std::numeric_limits<std::uint32_t>::max()));
  v = static_cast<std::uint32_t>(readInteger(n, path, c));
}

void read(const YAML::Node& n, const std::string& path, bool& v, const Spec&) {
  bool ok = n.IsScalar();
  if (ok) {
    try {
      v = n.as<bool>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  if (!ok) fail(path, "expected true or false, got " + got(n));
}

void read(const YAML::Node& n, const std::string& path, std::string& v, const Spec&) {
  if (n.IsNull()) {
    v.clear();
    return;
  }
  if (!n.IsScalar()) fail(path, "expected a string, got " + got(n));
  v = n.Scalar();
}

void expectList(const YAML::Node& n, const std::string& path, std::size_t size) {
  if (!n.IsSequence() || n.size() != size) {
    fail(path, "expected a list of " + std::to_string(size) + " numbers, got " +
                   (n.IsSequence() ? std::to_string(n.size()) + " entries" : got(n)));
  }
}

void read(const YAML::Node& n, const std::string& path, std::vector<double>& v, const Spec& s) {
  if (!n.IsSequence() || n.size() == 0)
    fail(path, "expected a non-empty list of numbers, got " + got(n));
  std::vector<double> out(n.size());
  for (std::size_t i = 0; i < n.size(); ++i)
    read(n[i], path + "[" + std::to_string(i) + "]", out[i], s);
  v = std::move(out);
}

void read(const YAML::Node& n, const std::string& path, std::vector<int>& v, const Spec& s) {
  if (!n.IsSequence() || n.size() == 0)
    fail(path, "expected a non-empty list of integers, got " + got(n));
  std::vector<int> out(n.size());
  for (std::size_t i = 0; i < n.size(); ++i) {
    // Integral numbers written as 75.0 were accepted before; keep them.
    const std::string p = path + "[" + std::to_string(i) + "]";
    double x = 0.0;
    Spec plain = s;
    plain.scale = 1.0;
    try {
      read(n[i], p, x, plain);
    } catch (const ConfigError&) {
      readInteger(n[i], p, s);  // throws the integer message
    }
    if (x != std::floor(x))
      fail(p, "expected an integer" + rangeClause(s.range) + ", got " + n[i].Scalar());
    out[i] = static_cast<int>(x);
  }
  v = std::move(out);
}

std::string readChoiceName(const YAML::Node& n, const std::string& path) {
  if (!n.IsScalar()) fail(path, "expected a name, got " + got(n));
  return n.Scalar();
}

void badChoice(const std::string& path, const std::string& value,
               const std::vector<std::string>& names) {
  std::string list;
  for (const auto& a : names) list += (list.empty() ? "" : ", ") + a;
  fail(path, "expected one of {" + list + "}, got '" + value + "'");
}

void checkNumber(const std::string& path, double stored, const Spec& s) {
  const double x = s.scale == 1.0 ? stored : stored / s.scale;
  // Scaled fields are compared in the stored unit (45 deg x k / k may exceed 45 by an ulp).
  const Range r = s.scale == 1.0 ? s.range : Range{s.range.lo * s.scale, s.range.hi * s.scale};
  if (!std::isfinite(x) || !inRange(stored, r))
    fail(path, "expected a " + std::string(std::isfinite(x) ? "" : "finite ") + "number" +
                   rangeClause(s.range) + ", got " + shortest(x));
}

void checkInteger(const std::string& path, long long v, const Spec& s) {
  if (!inRange(static_cast<double>(v), s.range))
    fail(path, "expected an integer" + rangeClause(s.range) + ", got " + std::to_string(v));
}

YAML::Node flowList() {
  YAML::Node n(YAML::NodeType::Sequence);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

YAML::Node write(double v, const Spec& s) { return YAML::Node(exactNumber(v, s.scale)); }
YAML::Node write(int v, const Spec&) { return YAML::Node(std::to_string(v)); }
YAML::Node write(std::uint32_t v, const Spec&) { return YAML::Node(std::to_string(v)); }
YAML::Node write(bool v, const Spec&) { return YAML::Node(std::string(v ? "true" : "false")); }
YAML::Node write(const std::string& v, const Spec&) { return YAML::Node(v); }
YAML::Node write(const std::vector<double>& v, const Spec& s) {
  YAML::Node n = flowList();
  for (double x : v) n.push_back(write(x, s));
  return n;
}
YAML::Node write(const std::vector<int>& v, const Spec& s) {
  YAML::Node n = flowList();
  for (int x : v) n.push_back(write(x, s));
  return n;
}

}  // namespace detail

YamlReader::YamlReader(const YAML::Node& node, std::string path)
    : node_(node), path_(std::move(path)) {
  if (!node_.IsDefined() || node_.IsNull()) node_ = YAML::Node(YAML::NodeType::Map);
  if (!node_.IsMap())
    fail(path_.empty() ? std::string("document") : path_, "expected a mapping, got " + got(node));
}

std::string YamlReader::keyPath(const std::string& key) const { return joinKey(path_, key); }

std::vector<std::string> YamlReader::keys() const {
  std::vector<std::string> out;
  for (const auto& kv : node_) out.push_back(kv.first.as<std::string>());
  return out;
}

std::optional<YAML::Node> YamlReader::take(const std::string& key, const Spec& s) {
  consumed_.insert(key);
  // Through a const node: the non-const operator[] may insert.
  const YAML::Node& self = node_;
  YAML::Node value = self[key];
  if (!value.IsDefined()) {
    if (s.must) fail(keyPath(key), "missing required key");
    return std::nullopt;
  }
  return value;
}

void YamlReader::interval(const char* key, double& lo, double& hi, const Spec& s) {
  std::array<double, 2> v{lo, hi};
  field(key, v, s);
  if (v[0] > v[1]) {
    fail(keyPath(key), "lower bound " + shortest(v[0]) + " exceeds upper bound " + shortest(v[1]));
  }
  lo = v[0];
  hi = v[1];
}

void YamlReader::numbered(const char* key, const char* prefix, std::vector<std::string>& v, int min,
                          int max, const Spec& s) {
  auto n = take(key, s);
  if (!n) return;
  YamlReader sub(*n, keyPath(key));
  std::vector<std::string> out;
  for (int i = 0; i < max; ++i) {
    const std::string k = prefix + std::to_string(i);
    const YAML::Node& self = sub.node_;
    if (!self[k].IsDefined()) break;
    std::string name;
    sub.field(k.c_str(), name, required());
    out.push_back(name);
  }
  if (static_cast<int>(out.size()) < min) {
    fail(keyPath(key), "needs " + std::string(prefix) + "0 (" + prefix + "0.." + prefix +
                           std::to_string(max - 1) + " in order)");
  }
  sub.finish();  // a gap or an index past max is an unknown key
  v = std::move(out);
}

void YamlReader::finish() const {
  std::string unknown;
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    if (!consumed_.count(key)) unknown += (unknown.empty() ? "" : ", ") + keyPath(key);
  }
  if (unknown.empty()) return;
  std::string known;
  for (const auto& k : consumed_) known += (known.empty() ? "" : ", ") + k;
  throw ConfigError(unknown + ": unknown key" + (known.empty() ? "" : " (known: " + known + ")"));
}

void YamlWriter::interval(const char* key, const double& lo, const double& hi, const Spec& s) {
  YAML::Node list = detail::flowList();
  list.push_back(detail::write(lo, s));
  list.push_back(detail::write(hi, s));
  node_[key] = list;
}

void YamlWriter::numbered(const char* key, const char* prefix, const std::vector<std::string>& v,
                          int, int, const Spec&) {
  YAML::Node sub(YAML::NodeType::Map);
  for (std::size_t i = 0; i < v.size(); ++i) sub[prefix + std::to_string(i)] = v[i];
  node_[key] = sub;
}

std::string emit(const YAML::Node& tree) {
  YAML::Emitter out;
  out << tree;
  return out.c_str();
}

std::string emitFlow(const YAML::Node& tree) {
  YAML::Emitter out;
  out << YAML::Flow << tree;
  return out.c_str();
}

YAML::Node loadYamlFile(const std::string& filename) {
  try {
    return YAML::LoadFile(filename);
  } catch (const YAML::BadFile&) {
    throw ConfigError(filename + ": cannot open file");
  } catch (const YAML::Exception& e) {
    throw ConfigError(filename + ": invalid YAML: " + e.what());
  }
}

YAML::Node parseYamlText(const std::string& text, const std::string& origin) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ": invalid YAML: " + e.what());
  }
}

namespace {

struct Segment {
  std::string key;
  int index = -1;
};

std::vector<Segment> splitPath(const std::string& path, const std::string& what) {
  std::vector<Segment> out;
  std::size_t start = 0;
  while (start <= path.size()) {
    const std::size_t dot = path.find('.', start);
    std::string part =
        path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    Segment seg;
    const std::size_t lb = part.find('[');
    if (lb != std::string::npos) {
      const std::string idx = part.substr(lb + 1, part.size() - lb - 2);
      if (part.back() != ']' || idx.empty() || idx.size() > 6 ||
          idx.find_first_not_of("0123456789") != std::string::npos)
        throw ConfigError(what + ": malformed index in '" + part + "'");
      seg.index = std::stoi(idx);
      part = part.substr(0, lb);
    }
    if (part.empty()) throw ConfigError(what + ": empty key in '" + path + "'");
    seg.key = part;
    out.push_back(seg);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return out;
}

std::string keysOf(const YAML::Node& map) {
  std::string s;
  for (const auto& kv : map) s += (s.empty() ? "" : ", ") + kv.first.as<std::string>();
  return s;
}

// Recursion instead of re-assigning a YAML::Node handle: yaml-cpp's Node::operator= writes
// through to the referenced node.
void setAt(YAML::Node node, const std::vector<Segment>& segs, std::size_t i,
           const std::string& prefix, const YAML::Node& value, const std::string& what) {
  const Segment& seg = segs[i];
  const std::string here = prefix.empty() ? seg.key : prefix + "." + seg.key;
  const YAML::Node& cnode = node;
  if (!cnode.IsMap() || !cnode[seg.key].IsDefined()) {
    throw ConfigError(what + ": unknown key " + here +
                      (cnode.IsMap() ? " (" + (prefix.empty() ? std::string("top level") : prefix) +
                                           " has: " + keysOf(cnode) + ")"
                                     : ""));
  }
  YAML::Node child = node[seg.key];
  std::string at = here;
  if (seg.index >= 0) {
    if (!child.IsSequence() || seg.index >= static_cast<int>(child.size())) {
      throw ConfigError(what + ": " + here + " has no entry [" + std::to_string(seg.index) + "]" +
                        (child.IsSequence() ? " (" + std::to_string(child.size()) + " entries)"
                                            : " (not a list)"));
    }
    at += "[" + std::to_string(seg.index) + "]";
    if (i + 1 == segs.size()) {
      child[seg.index] = value;
      return;
    }
    setAt(child[seg.index], segs, i + 1, at, value, what);
    return;
  }
  if (i + 1 == segs.size()) {
    if (child.IsMap()) throw ConfigError(what + ": " + here + " is a section, not a value");
    node[seg.key] = value;
    return;
  }
  setAt(child, segs, i + 1, at, value, what);
}

}  // namespace

void setKey(YAML::Node& tree, const std::string& assignment) {
  const std::string what = "--set " + assignment;
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) throw ConfigError(what + ": expected key.path=value");
  const std::vector<Segment> segs = splitPath(assignment.substr(0, eq), what);
  const YAML::Node value = [&] {
    try {
      YAML::Node v = YAML::Load(assignment.substr(eq + 1));
      return v.IsNull() ? YAML::Node(std::string()) : v;
    } catch (const YAML::Exception& e) {
      throw ConfigError(what + ": invalid value: " + e.msg);
    }
  }();
  if (value.IsMap()) throw ConfigError(what + ": set the keys of a section one by one");
  setAt(tree, segs, 0, "", value, what);
}

void writeTextFile(const std::string& file, const std::string& text) {
  std::ofstream f(file);
  f << text;
  f.close();
  if (!f) throw std::runtime_error("cannot write " + file);
}

void writeStdout(const std::string& text) {
  std::fwrite(text.data(), 1, text.size(), stdout);
  std::fflush(stdout);
}

std::string commentLines(const std::string& comment) {
  std::string text;
  std::string line;
  for (char ch : comment + "\n") {
    if (ch == '\n') {
      text += "# " + line + "\n";
      line.clear();
    } else {
      line += ch;
    }
  }
  return text;
}

std::string provenance(const std::string& source, const std::vector<std::string>& sets) {
  std::string s = "Resolved config (every key; read back with the same strict loader), from " +
                  (source.empty() ? std::string("the built-in defaults") : source);
  for (const std::string& a : sets) s += "\n  --set " + a;
  return s;
}

}  // namespace pronk::cfg
