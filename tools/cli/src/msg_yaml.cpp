// YAML -> CDR from the ros2msg definition text (see msg_yaml.hpp). The encoder follows
// Fast CDR's XCDR1 rules (what Fast DDS 2.x and rmw_fastrtps write): little endian, each
// primitive aligned to its size relative to the byte after the encapsulation header,
// strings = uint32 length incl. NUL + bytes + NUL, sequences = uint32 count + elements,
// fixed arrays = elements only. test_msg_yaml checks it byte for byte against the generated
// types for every registered message.
#include "pronk/cli/msg_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace pronk::cli {
namespace {

enum class Prim { kNone, kBool, kU8, kI8, kU16, kI16, kU32, kI32, kU64, kI64, kF32, kF64, kString };

Prim primOf(const std::string& t) {
  static const std::map<std::string, Prim> m = {
      {"bool", Prim::kBool},   {"byte", Prim::kU8},      {"char", Prim::kU8},
      {"uint8", Prim::kU8},    {"int8", Prim::kI8},      {"uint16", Prim::kU16},
      {"int16", Prim::kI16},   {"uint32", Prim::kU32},   {"int32", Prim::kI32},
      {"uint64", Prim::kU64},  {"int64", Prim::kI64},    {"float32", Prim::kF32},
      {"float64", Prim::kF64}, {"string", Prim::kString}};
  auto it = m.find(t);
  return it == m.end() ? Prim::kNone : it->second;
}

enum class ArrayKind { kNone, kFixed, kUnbounded, kBounded };

struct Field {
  std::string name;
  Prim prim = Prim::kNone;
  std::string msg;  //!< "pkg/Name" when not primitive
  ArrayKind array = ArrayKind::kNone;
  std::size_t array_size = 0;    //!< fixed size or upper bound
  std::size_t string_bound = 0;  //!< 0 = unbounded
  YAML::Node default_value;      //!< undefined when none given
};

struct Msg {
  std::string name;  //!< "pkg/Name" (services: "pkg/Name_Request")
  std::vector<Field> fields;
};

using MsgMap = std::map<std::string, Msg>;

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::string stripComment(const std::string& line) {
  char quote = 0;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quote != 0) {
      if (c == quote) quote = 0;
    } else if (c == '\'' || c == '"') {
      quote = c;
    } else if (c == '#') {
      return line.substr(0, i);
    }
  }
  return line;
}

std::size_t parseSize(const std::string& s, const std::string& what) {
  char* end = nullptr;
  const unsigned long long v = std::strtoull(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0') throw std::runtime_error("bad " + what + " '" + s + "'");
  return static_cast<std::size_t>(v);
}

Field parseField(const std::string& type_tok, const std::string& rest, const std::string& pkg) {
  Field f;
  std::string t = type_tok;
  const auto br = t.find('[');
  if (br != std::string::npos) {
    const std::string inner = t.substr(br + 1, t.size() - br - 2);
    if (t.back() != ']') throw std::runtime_error("bad array type '" + type_tok + "'");
    if (inner.empty()) {
      f.array = ArrayKind::kUnbounded;
    } else if (inner.rfind("<=", 0) == 0) {
      f.array = ArrayKind::kBounded;
      f.array_size = parseSize(inner.substr(2), "array bound");
    } else {
      f.array = ArrayKind::kFixed;
      f.array_size = parseSize(inner, "array size");
    }
    t = t.substr(0, br);
  }
  const auto sb = t.find("<=");
  if (sb != std::string::npos) {
    f.string_bound = parseSize(t.substr(sb + 2), "string bound");
    t = t.substr(0, sb);
  }
  f.prim = primOf(t);
  if (f.prim == Prim::kNone) {
    if (t == "wstring") throw std::runtime_error("wstring fields are not supported");
    if (t == "Header") t = "std_msgs/Header";
    const auto slash = t.find('/');
    if (slash == std::string::npos) {
      f.msg = pkg + "/" + t;
    } else {
      // "pkg/msg/Name" or "pkg/Name"
      const auto last = t.rfind('/');
      f.msg = t.substr(0, slash) + "/" + t.substr(last + 1);
    }
  }
  std::istringstream is(rest);
  is >> f.name;
  std::string def;
  std::getline(is, def);
  def = trim(def);
  if (!def.empty()) f.default_value = YAML::Load(def);
  return f;
}

/// Parses the root message and every "MSG: pkg/Type" dependency of a definition text.
MsgMap parseDefinition(const msgs::TypeInfo& info, std::string* root) {
  // Root name: "pkg/msg/Name" -> "pkg/Name"; "pkg/srv/Name_Request" -> "pkg/Name_Request".
  const auto first = info.ros_name.find('/');
  const auto last = info.ros_name.rfind('/');
  *root = info.ros_name.substr(0, first) + "/" + info.ros_name.substr(last + 1);
  MsgMap out;
  Msg* cur = &out[*root];
  cur->name = *root;
  std::string pkg = info.ros_name.substr(0, first);
  std::istringstream in(info.definition);
  std::string line;
  while (std::getline(in, line)) {
    if (line.size() >= 80 && line.find_first_not_of('=') == std::string::npos) continue;
    if (line.rfind("MSG: ", 0) == 0) {
      const std::string n = trim(line.substr(5));
      cur = &out[n];
      cur->name = n;
      pkg = n.substr(0, n.find('/'));
      continue;
    }
    const std::string s = trim(stripComment(line));
    if (s.empty()) continue;
    const auto sp = s.find_first_of(" \t");
    if (sp == std::string::npos) throw std::runtime_error("bad definition line '" + s + "'");
    const std::string type_tok = s.substr(0, sp);
    const std::string rest = trim(s.substr(sp));
    const auto eq = rest.find('=');
    const auto name_end = rest.find_first_of(" \t=");
    if (eq != std::string::npos && (name_end == std::string::npos || name_end >= eq ||
                                    trim(rest.substr(name_end, eq - name_end)).empty())) {
      continue;  // constant
    }
    cur->fields.push_back(parseField(type_tok, rest, pkg));
  }
  return out;
}

class Writer {
 public:
  Writer() : b_{0x00, 0x01, 0x00, 0x00} {}  // CDR_LE encapsulation
  void align(std::size_t n) {
    while ((b_.size() - 4) % n != 0) b_.push_back(0);
  }
  template <typename T>
  void put(T v) {
    align(sizeof(T));
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, &v, sizeof(T));  // host is little endian (x86-64, aarch64)
    b_.insert(b_.end(), raw, raw + sizeof(T));
  }
  void putString(const std::string& s) {
    put<uint32_t>(static_cast<uint32_t>(s.size() + 1));
    b_.insert(b_.end(), s.begin(), s.end());
    b_.push_back(0);
  }
  std::vector<uint8_t> take() { return std::move(b_); }

 private:
  std::vector<uint8_t> b_;
};

class Encoder {
 public:
  explicit Encoder(const MsgMap& msgs) : msgs_(msgs) {}

  void message(const std::string& type, const YAML::Node& v, const std::string& path) {
    auto it = msgs_.find(type);
    if (it == msgs_.end()) throw std::runtime_error("definition of " + type + " missing");
    const Msg& m = it->second;
    const bool empty_value = !v.IsDefined() || v.IsNull() || (v.IsScalar() && v.Scalar().empty());
    if (type == "builtin_interfaces/Time" && v.IsDefined() && v.IsScalar() && v.Scalar() == "now") {
      const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                          std::chrono::system_clock::now().time_since_epoch())
                          .count();
      w_.put<int32_t>(static_cast<int32_t>(ns / 1000000000));
      w_.put<uint32_t>(static_cast<uint32_t>(ns % 1000000000));
      return;
    }
    if (!empty_value && !v.IsMap()) {
      throw std::invalid_argument(where(path) + "expected a mapping for " + type);
    }
    std::set<std::string> names;
    for (const auto& f : m.fields) names.insert(f.name);
    if (m.fields.empty()) names.insert("structure_needs_at_least_one_member");
    if (!empty_value) {
      for (const auto& kv : v) {
        const std::string k = kv.first.as<std::string>();
        if (names.count(k) == 0) {
          std::string list;
          for (const auto& f : m.fields) list += (list.empty() ? "" : ", ") + f.name;
          throw std::invalid_argument(where(path) + "unknown field '" + k + "' in " + type +
                                      " (fields: " + (list.empty() ? "none" : list) + ")");
        }
      }
    }
    if (m.fields.empty()) {  // rosidl gives empty structs one uint8 member
      w_.put<uint8_t>(0);
      return;
    }
    for (const auto& f : m.fields) {
      const YAML::Node given = empty_value ? YAML::Node() : v[f.name];
      const bool use_default = !given.IsDefined() || given.IsNull();
      field(f, use_default ? f.default_value : given, path.empty() ? f.name : path + "." + f.name);
    }
  }

  std::vector<uint8_t> take() { return w_.take(); }

 private:
  static std::string where(const std::string& path) { return path.empty() ? "" : path + ": "; }

  void field(const Field& f, const YAML::Node& v, const std::string& path) {
    if (f.array == ArrayKind::kNone) {
      element(f, v, path);
      return;
    }
    const bool given = v.IsDefined() && !v.IsNull();
    if (given && !v.IsSequence()) throw std::invalid_argument(path + ": expected a list");
    const std::size_t n = given ? v.size() : 0;
    if (f.array == ArrayKind::kFixed) {
      if (given && n != f.array_size) {
        throw std::invalid_argument(path + ": expected " + std::to_string(f.array_size) +
                                    " elements, got " + std::to_string(n));
      }
      for (std::size_t i = 0; i < f.array_size; ++i) {
        element(f, given ? v[i] : YAML::Node(), path + "[" + std::to_string(i) + "]");
      }
      return;
    }
    if (f.array == ArrayKind::kBounded && n > f.array_size) {
      throw std::invalid_argument(path + ": at most " + std::to_string(f.array_size) +
                                  " elements, got " + std::to_string(n));
    }
    w_.put<uint32_t>(static_cast<uint32_t>(n));
    for (std::size_t i = 0; i < n; ++i) element(f, v[i], path + "[" + std::to_string(i) + "]");
  }

  void element(const Field& f, const YAML::Node& v, const std::string& path) {
    if (f.prim == Prim::kNone) {
      message(f.msg, v, path);
      return;
    }
    const bool given = v.IsDefined() && !v.IsNull();
    if (given && !v.IsScalar()) throw std::invalid_argument(path + ": expected a scalar");
    const std::string s = given ? v.Scalar() : std::string();
    switch (f.prim) {
      case Prim::kBool: {
        bool b = false;
        if (given && !YAML::convert<bool>::decode(v, b)) {
          throw std::invalid_argument(path + ": expected true or false, got '" + s + "'");
        }
        w_.put<uint8_t>(b ? 1 : 0);
        break;
      }
      case Prim::kU8:
        w_.put<uint8_t>(static_cast<uint8_t>(unsignedValue(s, given, 0xFF, path)));
        break;
      case Prim::kU16:
        w_.put<uint16_t>(static_cast<uint16_t>(unsignedValue(s, given, 0xFFFF, path)));
        break;
      case Prim::kU32:
        w_.put<uint32_t>(static_cast<uint32_t>(unsignedValue(s, given, 0xFFFFFFFFull, path)));
        break;
      case Prim::kU64:
        w_.put<uint64_t>(unsignedValue(s, given, ~0ull, path));
        break;
      case Prim::kI8:
        w_.put<int8_t>(static_cast<int8_t>(signedValue(s, given, 127, path)));
        break;
      case Prim::kI16:
        w_.put<int16_t>(static_cast<int16_t>(signedValue(s, given, 32767, path)));
        break;
      case Prim::kI32:
        w_.put<int32_t>(static_cast<int32_t>(signedValue(s, given, 2147483647ll, path)));
        break;
      case Prim::kI64:
        w_.put<int64_t>(signedValue(s, given, std::numeric_limits<int64_t>::max(), path));
        break;
      case Prim::kF32: {
        const double d = floatValue(v, given, path);
        if (std::isfinite(d) && std::fabs(d) > std::numeric_limits<float>::max()) {
          throw std::invalid_argument(path + ": " + s + " is out of range for float32");
        }
        w_.put<float>(static_cast<float>(d));
        break;
      }
      case Prim::kF64:
        w_.put<double>(floatValue(v, given, path));
        break;
      case Prim::kString:
        if (f.string_bound > 0 && s.size() > f.string_bound) {
          throw std::invalid_argument(path + ": at most " + std::to_string(f.string_bound) +
                                      " characters");
        }
        w_.putString(s);
        break;
      case Prim::kNone:
        break;
    }
  }

  static uint64_t unsignedValue(const std::string& s, bool given, uint64_t max,
                                const std::string& path) {
    if (!given) return 0;
    errno = 0;
    char* end = nullptr;
    const bool hex = s.rfind("0x", 0) == 0;
    const unsigned long long v = std::strtoull(s.c_str(), &end, hex ? 16 : 10);
    if (s.empty() || s[0] == '-' || *end != '\0' || errno == ERANGE || v > max) {
      throw std::invalid_argument(path + ": expected an integer in [0, " + std::to_string(max) +
                                  "], got '" + s + "'");
    }
    return v;
  }
  static int64_t signedValue(const std::string& s, bool given, int64_t max,
                             const std::string& path) {
    if (!given) return 0;
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(s.c_str(), &end, 10);
    if (s.empty() || *end != '\0' || errno == ERANGE || v > max || v < -max - 1) {
      throw std::invalid_argument(path + ": expected an integer in [" + std::to_string(-max - 1) +
                                  ", " + std::to_string(max) + "], got '" + s + "'");
    }
    return v;
  }
  static double floatValue(const YAML::Node& v, bool given, const std::string& path) {
    if (!given) return 0.0;
    double d = 0.0;
    if (!YAML::convert<double>::decode(v, d)) {
      throw std::invalid_argument(path + ": expected a number, got '" + v.Scalar() + "'");
    }
    return d;
  }

  const MsgMap& msgs_;
  Writer w_;
};

}  // namespace

const msgs::TypeInfo& findTypeOrThrow(const std::string& name) {
  const msgs::TypeInfo* t = msgs::findType(name);
  if (t == nullptr) {
    // "pkg/Name" -> "pkg/msg/Name" (ros2 accepts both)
    const auto slash = name.find('/');
    if (slash != std::string::npos && name.find('/', slash + 1) == std::string::npos) {
      t = msgs::findType(name.substr(0, slash) + "/msg" + name.substr(slash));
    }
  }
  if (t == nullptr) {
    std::string known;
    for (const auto& i : msgs::allTypes()) {
      if (i.ros_name.find("/msg/") != std::string::npos) known += " " + i.ros_name;
    }
    throw std::invalid_argument("unknown message type '" + name + "' (known:" + known + ")");
  }
  return *t;
}

std::vector<uint8_t> yamlToCdr(const msgs::TypeInfo& info, const YAML::Node& value) {
  std::string root;
  MsgMap msgs;
  try {
    msgs = parseDefinition(info, &root);
  } catch (const std::exception& e) {
    throw std::runtime_error("definition of " + info.ros_name + ": " + e.what());
  }
  Encoder enc(msgs);
  enc.message(root, value, "");
  return enc.take();
}

std::vector<uint8_t> yamlToCdr(const msgs::TypeInfo& info, const std::string& yaml_text) {
  YAML::Node n;
  try {
    n = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument("bad YAML '" + yaml_text + "': " + e.what());
  }
  return yamlToCdr(info, n);
}

}  // namespace pronk::cli
