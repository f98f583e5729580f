// Fast DDS backend: the generic (serialized CDR) type, subscription and publisher.
#include "dds_impl.hpp"

namespace pronk::services {

// ------------------------------------------------------------------ generic

namespace {
class SerializedType : public fdds::TopicDataType {
 public:
  explicit SerializedType(const std::string& name) {
    setName(name.c_str());
    m_typeSize = 64 * 1024;  // initial payload; PREALLOCATED_WITH_REALLOC grows it
    m_isGetKeyDefined = false;
  }
  bool serialize(void* data, frtps::SerializedPayload_t* payload) override {
    auto* v = static_cast<std::vector<uint8_t>*>(data);
    if (v->size() < 4) return false;  // needs the encapsulation header
    if (payload->max_size < v->size()) payload->reserve(static_cast<uint32_t>(v->size()));
    std::memcpy(payload->data, v->data(), v->size());
    payload->length = static_cast<uint32_t>(v->size());
    payload->encapsulation = (*v)[1] == 1 ? CDR_LE : CDR_BE;
    return true;
  }
  bool deserialize(frtps::SerializedPayload_t* payload, void* data) override {
    auto* v = static_cast<std::vector<uint8_t>*>(data);
    v->assign(payload->data, payload->data + payload->length);
    return true;
  }
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override {
    return
        [data] { return static_cast<uint32_t>(static_cast<std::vector<uint8_t>*>(data)->size()); };
  }
  void* createData() override { return new std::vector<uint8_t>(); }
  void deleteData(void* data) override { delete static_cast<std::vector<uint8_t>*>(data); }
  bool getKey(void*, frtps::InstanceHandle_t*, bool) override { return false; }
};
}  // namespace

fdds::TopicDataType* makeSerializedType(const std::string& dds_type_name) {
  return new SerializedType(dds_type_name);
}

GenericSubscription::GenericSubscription(const Node& node, const std::string& topic,
                                         const std::string& dds_type_name, const Qos& qos,
                                         Callback cb, bool raw_dds_topic)
    : type_(makeSerializedType(dds_type_name)), cb_(std::move(cb)), node_(detail::nodeImpl(node)) {
  const std::string dds_topic = raw_dds_topic ? topic : topicToDds(node.resolve(topic));
  std::function<void()> on_data;
  if (cb_) on_data = [this] { dispatch(); };
  reader_ = std::make_unique<detail::ReaderBase>(node_, dds_topic, type_.get(), qos, true,
                                                 std::move(on_data));
  reader_->enable();
}

GenericSubscription::~GenericSubscription() = default;  // reader_ deleted before being nulled

bool GenericSubscription::take(SerializedMessage& out) {
  return reader_->take(&out.data, &out.info);
}

void GenericSubscription::dispatch() {
  SerializedMessage m;
  while (reader_->take(&m.data, &m.info)) {
    try {
      cb_(m);
    } catch (const std::exception& e) {
      detail::logCallbackError(node_,
                               "generic subscription " + reader_->ddsTopic() + ": " + e.what());
    }
  }
}

int GenericSubscription::matchedPublishers() const { return reader_->matchedWriters(); }
bool GenericSubscription::waitForPublishers(int n, std::chrono::nanoseconds timeout) const {
  return reader_->waitForWriters(n, timeout);
}
const std::string& GenericSubscription::ddsTopic() const { return reader_->ddsTopic(); }

GenericPublisher::GenericPublisher(const Node& node, const std::string& topic,
                                   const std::string& dds_type_name, const Qos& qos,
                                   bool raw_dds_topic)
    : type_(makeSerializedType(dds_type_name)) {
  const std::string dds_topic = raw_dds_topic ? topic : topicToDds(node.resolve(topic));
  writer_ = std::make_unique<detail::WriterBase>(detail::nodeImpl(node), dds_topic, type_.get(),
                                                 qos, true);
}

GenericPublisher::~GenericPublisher() { writer_.reset(); }

bool GenericPublisher::publish(const std::vector<uint8_t>& cdr) {
  return writer_->write(const_cast<std::vector<uint8_t>*>(&cdr));
}
int GenericPublisher::matchedSubscriptions() const { return writer_->matchedReaders(); }
bool GenericPublisher::waitForSubscriptions(int n, std::chrono::nanoseconds timeout) const {
  return writer_->waitForReaders(n, timeout);
}
bool GenericPublisher::waitForAcknowledgments(std::chrono::nanoseconds timeout) const {
  return writer_->waitForAcknowledgments(timeout);
}

}  // namespace pronk::services
