// One field list per config struct (Drake-style): a struct lists its fields once, in
//
//   template <class Archive> void serialize(Archive& a) {
//     a.field("tol", tol, cfg::in(1e-14, 1e-2));            // optional: the default stays
//     a.field("m_kg", m_kg, cfg::positive().required());    // required key
//     a.field("theta_virt_deg", theta_virt_rad, cfg::in(1, 45).required().scaled(kDeg));
//     a.choice("hessian", hessian, {{"exact", "exact"}, {"limited-memory", "limited-memory"}});
//     a.interval("h_s", h_s.lo, h_s.hi, cfg::positive());  // [lo, hi], lo <= hi
//     a.section("solver", solver);                          // nested struct with serialize()
//     a.group("grid", [&](auto& g) { g.field("N", N, cfg::in(3, 2000)); });  // nested keys
//   }
//
// and every archive visits that list: the strict YAML reader, the YAML writer of the resolved
// config and the `--set key.path=value` override applier (pronk/common/archive_yaml.hpp), and
// KeyList below (the leaf keys, e.g. for the planner's request overrides). The unit lives in
// the key name (SI, docs/architecture.md "Configs"); one Spec = the one allowed range of the
// quantity. This header knows nothing of YAML or DDS, so core headers can include it.
#pragma once

#include <array>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace pronk {

/// Closed numeric interval used for range checks.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  static Range AtLeast(double lo) { return {lo, std::numeric_limits<double>::infinity()}; }
  static Range Positive() {
    return {std::numeric_limits<double>::min(), std::numeric_limits<double>::infinity()};
  }
  static Range NonNegative() { return AtLeast(0.0); }
  static Range Any() { return {}; }
};

namespace cfg {

/// How one field is read: allowed range, whether the key must be present, and the factor from
/// the file's unit to the stored one (stored = file value x scale, e.g. deg -> rad).
struct Spec {
  Range range;
  bool must = false;
  double scale = 1.0;
  Spec required() const {
    Spec s = *this;
    s.must = true;
    return s;
  }
  Spec scaled(double k) const {
    Spec s = *this;
    s.scale = k;
    return s;
  }
};

inline Spec any() { return {}; }
inline Spec in(double lo, double hi) { return Spec{Range{lo, hi}}; }
inline Spec positive() { return Spec{Range::Positive()}; }
inline Spec nonNegative() { return Spec{Range::NonNegative()}; }
inline Spec atLeast(double lo) { return Spec{Range::AtLeast(lo)}; }
inline Spec required() { return Spec{}.required(); }

/// The names of an enumerated field and the value each stands for.
template <class E>
using Choices = std::initializer_list<std::pair<const char*, E>>;

/// "[1, 100000]", "> 0", ">= 0", "(0, 5]": the range as messages show it.
std::string describeRange(const Range& r);

/// What every archive does the same way, written once (CRTP base of the archives): a section is
/// a group visited by the nested struct's field list; a named map is a group holding one group
/// per item, keyed by its name. The strict reader reads named maps by the file's keys instead and
/// hides namedMap with its own.
template <class Derived>
class ArchiveBase {
 public:
  template <class T>
  void section(const char* key, T& obj, const Spec& s = {}) {
    self().group(
        key, [&](auto& sub) { obj.serialize(sub); }, s);
  }
  template <class T, class F>
  void namedMap(const char* key, std::vector<T>& items, std::string T::*name, F&& visit,
                const Spec& s = {}) {
    self().group(
        key,
        [&](auto& sub) {
          for (T& item : items) sub.group((item.*name).c_str(), [&](auto& g) { visit(g, item); });
        },
        s);
  }

 protected:
  /// "path.key", or "key" at the root.
  static std::string joinKey(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

 private:
  Derived& self() { return static_cast<Derived&>(*this); }
};

/// One leaf of a field list.
struct Leaf {
  enum class Kind { kNumber, kInteger, kBool, kString, kChoice };
  std::string path;  ///< dotted key path, e.g. "solver.max_iter"
  Kind kind = Kind::kNumber;
  int size = 0;  ///< 0 scalar, n fixed list of n (interval: 2), -1 list of any length
  Spec spec;
};

/// Archive that records every leaf key of a field list (no values are read or written).
class KeyList : public ArchiveBase<KeyList> {
 public:
  static constexpr bool kReading = false;
  explicit KeyList(std::string path = "") : path_(std::move(path)) {}

  template <class T>
  void field(const char* key, T&, const Spec& s = {}) {
    leaves_.push_back({keyPath(key), kindOf<T>(), sizeOf<T>(), s});
  }
  template <class E>
  void choice(const char* key, E&, Choices<E>, const Spec& s = {}) {
    leaves_.push_back({keyPath(key), Leaf::Kind::kChoice, 0, s});
  }
  void interval(const char* key, double&, double&, const Spec& s = {}) {
    leaves_.push_back({keyPath(key), Leaf::Kind::kNumber, 2, s});
  }
  void numbered(const char* key, const char* prefix, std::vector<std::string>& v, int, int max,
                const Spec& s = {}) {
    for (int i = 0; i < max && i < static_cast<int>(v.size()); ++i)
      leaves_.push_back(
          {keyPath(key) + "." + prefix + std::to_string(i), Leaf::Kind::kString, 0, s});
  }
  template <class F>
  void group(const char* key, F&& visit, const Spec& = {}) {
    KeyList sub(keyPath(key));
    visit(sub);
    leaves_.insert(leaves_.end(), sub.leaves_.begin(), sub.leaves_.end());
  }
  const std::vector<Leaf>& leaves() const { return leaves_; }

 private:
  std::string keyPath(const std::string& key) const { return joinKey(path_, key); }
  template <class T>
  static Leaf::Kind kindOf() {
    if constexpr (std::is_same_v<T, bool>) return Leaf::Kind::kBool;
    if constexpr (std::is_same_v<T, std::string>) return Leaf::Kind::kString;
    if constexpr (std::is_integral_v<T> || std::is_same_v<T, std::vector<int>>)
      return Leaf::Kind::kInteger;
    return Leaf::Kind::kNumber;
  }
  template <class T>
  struct ArraySize {
    static constexpr int value = 0;
  };
  template <class U, std::size_t N>
  struct ArraySize<std::array<U, N>> {
    static constexpr int value = static_cast<int>(N);
  };
  template <class T>
  static int sizeOf() {
    if constexpr (std::is_same_v<T, std::vector<double>> || std::is_same_v<T, std::vector<int>>)
      return -1;
    return ArraySize<T>::value;
  }

  std::string path_;
  std::vector<Leaf> leaves_;
};

/// The leaves of `obj`'s field list.
template <class T>
std::vector<Leaf> keyList(T obj) {
  KeyList k;
  obj.serialize(k);
  return k.leaves();
}

}  // namespace cfg
}  // namespace pronk
