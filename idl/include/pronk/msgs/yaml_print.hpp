// Internal helpers of the generated YAML printers (see type_registry.hpp).
// Include after the declarations of every detail::printYaml overload.
#pragma once

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <fastrtps/utils/fixed_size_string.hpp>

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "pronk/msgs/type_registry.hpp"

namespace pronk::msgs::detail {

inline void printValue(std::ostream& os, double v) {
  if (std::isnan(v)) {
    os << ".nan";
    return;
  }
  if (std::isinf(v)) {
    os << (v > 0 ? ".inf" : "-.inf");
    return;
  }
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof(buf), v);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  os << s;
}
inline void printValue(std::ostream& os, float v) {
  if (std::isnan(v) || std::isinf(v)) {
    printValue(os, static_cast<double>(v));
    return;
  }
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof(buf), v);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  os << s;
}
inline void printValue(std::ostream& os, bool v) { os << (v ? "true" : "false"); }
inline void printValue(std::ostream& os, uint8_t v) { os << static_cast<unsigned>(v); }
inline void printValue(std::ostream& os, int8_t v) { os << static_cast<int>(v); }
inline void printValue(std::ostream& os, char v) { os << static_cast<int>(v); }
template <typename T>
inline std::enable_if_t<std::is_integral_v<T> && (sizeof(T) > 1)> printValue(std::ostream& os,
                                                                             T v) {
  os << v;
}
inline void printValue(std::ostream& os, const std::string& v) {
  os << '\'';
  for (char c : v) {
    if (c == '\'')
      os << "''";
    else if (c == '\n')
      os << ' ';
    else
      os << c;
  }
  os << '\'';
}
// Bounded strings (string<=N, e.g. rmw_dds_common/NodeEntitiesInfo): fastddsgen's fixed_string
// would otherwise convert to bool and print "true".
template <size_t N>
inline void printValue(std::ostream& os, const eprosima::fastrtps::fixed_string<N>& v) {
  printValue(os, std::string(v.c_str()));
}

template <typename Seq>
void printSeq(std::ostream& os, const Seq& seq) {
  os << '[';
  bool first = true;
  for (const auto& v : seq) {
    if (!first) os << ", ";
    first = false;
    printValue(os, static_cast<std::decay_t<decltype(v)>>(v));
  }
  os << ']';
}
inline void printSeq(std::ostream& os, const std::vector<bool>& seq) {
  os << '[';
  for (std::size_t i = 0; i < seq.size(); ++i) os << (i ? ", " : "") << (seq[i] ? "true" : "false");
  os << ']';
}

template <typename T, typename PubSub>
TypeInfo makeInfo(const char* ros, const char* dds, const char* definition) {
  TypeInfo info;
  info.ros_name = ros;
  info.dds_name = dds;
  info.definition = definition;
  info.create_type_support = []() -> eprosima::fastdds::dds::TopicDataType* {
    return new PubSub();
  };
  const std::string dds_name = dds;
  info.print_yaml = [dds_name](const unsigned char* data, std::size_t size, std::ostream& os) {
    T msg;
    try {
      eprosima::fastcdr::FastBuffer buf(reinterpret_cast<char*>(const_cast<unsigned char*>(data)),
                                        size);
      eprosima::fastcdr::Cdr cdr(buf, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                                 eprosima::fastcdr::Cdr::DDS_CDR);
      cdr.read_encapsulation();
      msg.deserialize(cdr);
    } catch (const eprosima::fastcdr::exception::Exception& e) {
      throw std::runtime_error("cannot deserialize " + dds_name + ": " + e.what());
    }
    printYaml(os, msg, 0);
  };
  info.make_sample = [](uint64_t seed) {
    T msg;
    uint64_t k = seed;
    fillSample(msg, k);
    PubSub type;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&msg)());
    if (!type.serialize(&msg, &payload)) throw std::runtime_error("cannot serialize sample");
    return std::vector<uint8_t>(payload.data, payload.data + payload.length);
  };
  return info;
}

}  // namespace pronk::msgs::detail
