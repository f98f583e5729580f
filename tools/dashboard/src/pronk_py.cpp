// pronk_py: Python binding of pronk's type-agnostic subscription API (pronk::services's
// GenericSubscription and graph + the generated pronk_msgs type registry) for machines
// without ROS 2.
//
//   import pronk_py
//   sub = pronk_py.Subscriber(["/joint_states", "/base_state"])
//   for topic, ros_type, stamp_ns, msg in sub.poll():   # msg is a dict
//       ...
//
// Topics are subscribed when a publisher is discovered, with its reliability and
// durability; each message is decoded by the generated CDR->YAML printer and
// returned as the dict yaml.safe_load gives (field names as in the .msg files).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "pronk/msgs/type_registry.hpp"
#include "pronk/services/context.hpp"
#include "pronk/services/generic.hpp"
#include "pronk/services/graph.hpp"
#include "pronk/services/node.hpp"

namespace py = pybind11;
namespace services = pronk::services;
using pronk::msgs::ddsToRosTypeName;

namespace {

struct Sample {
  std::string topic;  // ROS name
  std::string dds_type;
  int64_t stamp_ns;
  std::vector<uint8_t> data;
};

int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

class Subscriber {
 public:
  explicit Subscriber(const std::vector<std::string>& topics, size_t max_queue)
      : max_queue_(max_queue) {
    for (const auto& t : topics) wanted_.insert(t.empty() || t[0] == '/' ? t : "/" + t);
    node_ = std::make_unique<services::Node>("pronk_dashboard");
  }
  ~Subscriber() { close(); }

  // Returns [(topic, ros_type, receive_time_ns, dict)], oldest first.
  py::list poll(size_t max_messages) {
    if (!node_) throw std::runtime_error("pronk_py.Subscriber is closed");
    subscribeDiscovered();
    std::deque<Sample> batch;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      while (!queue_.empty() && batch.size() < max_messages) {
        batch.push_back(std::move(queue_.front()));
        queue_.pop_front();
      }
    }
    // yaml.safe_load semantics; libyaml's CSafeLoader (much faster) when PyYAML has it.
    py::module_ yaml = py::module_::import("yaml");
    py::object loader =
        py::hasattr(yaml, "CSafeLoader") ? yaml.attr("CSafeLoader") : yaml.attr("SafeLoader");
    py::object load = yaml.attr("load");
    py::list out;
    for (const auto& s : batch) {
      const auto* type = pronk::msgs::findType(s.dds_type);
      py::object msg;
      if (type) {
        std::ostringstream os;
        try {
          type->print_yaml(s.data.data(), s.data.size(), os);
          msg = load(os.str(), py::arg("Loader") = loader);
        } catch (const std::exception& e) {
          ++decode_errors_;
          continue;
        }
      } else {
        py::dict d;
        d["_raw_cdr"] = py::bytes(reinterpret_cast<const char*>(s.data.data()), s.data.size());
        msg = d;
      }
      out.append(py::make_tuple(s.topic, ddsToRosTypeName(s.dds_type), s.stamp_ns, msg));
    }
    return out;
  }

  std::map<std::string, std::string> subscribed() const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::map<std::string, std::string> out;
    for (const auto& [name, t] : readers_) out[name] = ddsToRosTypeName(t.dds_type);
    return out;
  }

  uint64_t dropped() const { return dropped_; }
  uint64_t decodeErrors() const { return decode_errors_; }

  void close() {
    readers_.clear();
    node_.reset();
  }

 private:
  struct TopicReader {
    std::string dds_type;
    std::unique_ptr<services::GenericSubscription> reader;
  };

  // Subscribes every wanted ROS topic whose first publisher appeared, with that publisher's
  // reliability and durability (so best effort and latched writers both match).
  void subscribeDiscovered() {
    services::GraphCache& graph = node_->context().graph();
    const uint64_t version = graph.version();
    if (version == graph_seen_) return;
    graph_seen_ = version;
    for (const services::EndpointInfo& w : graph.endpoints()) {
      if (!w.is_writer || w.dds_topic.rfind("rt/", 0) != 0) continue;
      const std::string name = w.dds_topic.substr(2);
      if (!wanted_.empty() && !wanted_.count(name)) continue;
      if (readers_.count(name)) continue;
      services::Qos q = services::Qos().keepLast(1000);
      q.reliability = w.qos.reliability;
      q.durability = w.qos.durability;
      const std::string dds_type = w.dds_type;
      auto reader = std::make_unique<services::GenericSubscription>(
          *node_, w.dds_topic, dds_type, q,
          [this, name, dds_type](const services::SerializedMessage& m) {
            std::lock_guard<std::mutex> lock(mutex_);
            if (queue_.size() >= max_queue_) {
              // Full: drop this topic's oldest queued message (a fast stream must not push out
              // the rare ones: the latched plan, stride results), else the oldest of all.
              auto it = std::find_if(queue_.begin(), queue_.end(),
                                     [&](const Sample& q) { return q.topic == name; });
              queue_.erase(it != queue_.end() ? it : queue_.begin());
              ++dropped_;
            }
            queue_.push_back({name, dds_type, nowNs(), m.data});
          },
          /*raw_dds_topic=*/true);
      std::lock_guard<std::mutex> lock(mutex_);
      readers_[name] = {dds_type, std::move(reader)};
    }
  }

  size_t max_queue_;
  std::set<std::string> wanted_;
  mutable std::mutex mutex_;
  uint64_t graph_seen_ = 0;
  std::deque<Sample> queue_;
  std::map<std::string, TopicReader> readers_;
  uint64_t dropped_ = 0;
  uint64_t decode_errors_ = 0;
  std::unique_ptr<services::Node> node_;  // last: destroyed first
};

}  // namespace

PYBIND11_MODULE(pronk_py, m) {
  m.doc() = "pronk's DDS subscription API for Python (no ROS 2 needed)";
  py::class_<Subscriber>(m, "Subscriber")
      .def(py::init<const std::vector<std::string>&, size_t>(),
           py::arg("topics") = std::vector<std::string>{}, py::arg("max_queue") = 100000,
           "Subscribes to the given ROS topic names (all when empty) as publishers appear.")
      .def("poll", &Subscriber::poll, py::arg("max_messages") = 100000,
           "Received messages as [(topic, ros_type, receive_time_ns, dict)], oldest first.")
      .def("subscribed", &Subscriber::subscribed, "Topics subscribed so far: {topic: ros_type}.")
      .def_property_readonly("dropped", &Subscriber::dropped)
      .def_property_readonly("decode_errors", &Subscriber::decodeErrors)
      .def("close", &Subscriber::close);
  m.def("known_types", [] {
    std::vector<std::string> out;
    for (const auto& t : pronk::msgs::allTypes()) out.push_back(t.ros_name);
    return out;
  });
  m.def("domain_id", &services::domainIdFromEnvironment);
}
