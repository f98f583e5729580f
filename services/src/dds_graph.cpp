// Fast DDS backend: the graph cache fed by the participant's discovery listener.
#include "dds_impl.hpp"

namespace pronk::services {

// ------------------------------------------------------------------ graph cache

void GraphCache::update(const EndpointInfo& e, bool alive) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (alive) {
      by_guid_[e.guid] = e;
    } else {
      by_guid_.erase(e.guid);
    }
    ++version_;
  }
  cv_.notify_all();
}

void GraphCache::removeParticipant(const std::string& guid_prefix) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::string key = guid_prefix + "|";
    for (auto it = by_guid_.begin(); it != by_guid_.end();) {
      it = it->first.compare(0, key.size(), key) == 0 ? by_guid_.erase(it) : std::next(it);
    }
    ++version_;
  }
  cv_.notify_all();
}

uint64_t GraphCache::version() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return version_;
}

std::vector<EndpointInfo> GraphCache::endpoints() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<EndpointInfo> out;
  for (const auto& kv : by_guid_) out.push_back(kv.second);
  return out;
}

std::vector<TopicInfo> GraphCache::topics() const {
  std::map<std::pair<std::string, std::string>, TopicInfo> acc;
  for (const EndpointInfo& e : endpoints()) {
    TopicInfo& t = acc[{e.dds_topic, e.dds_type}];
    t.dds_topic = e.dds_topic;
    t.ros_name = e.ros_name;
    t.dds_type = e.dds_type;
    t.ros_type = e.ros_type;
    if (e.is_writer) {
      ++t.writers;
      t.writer_qos.push_back(e.qos);
    } else {
      ++t.readers;
    }
  }
  std::vector<TopicInfo> out;
  for (auto& kv : acc) out.push_back(kv.second);
  return out;
}

bool GraphCache::waitForWriter(const std::string& dds_topic, std::chrono::milliseconds timeout,
                               EndpointInfo* out) const {
  std::unique_lock<std::mutex> lock(mutex_);
  auto find = [&]() -> const EndpointInfo* {
    for (const auto& kv : by_guid_) {
      if (kv.second.is_writer && kv.second.dds_topic == dds_topic) return &kv.second;
    }
    return nullptr;
  };
  const EndpointInfo* found = nullptr;
  cv_.wait_for(lock, timeout, [&] { return (found = find()) != nullptr; });
  if (found != nullptr && out != nullptr) *out = *found;
  return found != nullptr;
}

}  // namespace pronk::services
