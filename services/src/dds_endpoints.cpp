// Fast DDS backend: typed and serialized writers and readers.
#include "dds_impl.hpp"

namespace pronk::services {

namespace detail {

// ------------------------------------------------------------------ writer

struct WriterBase::Impl : public fdds::DataWriterListener {
  std::shared_ptr<NodeImpl> node;
  std::string dds_topic;
  fdds::Topic* topic = nullptr;
  fdds::DataWriter* writer = nullptr;
  mutable std::mutex mutex;
  mutable std::condition_variable cv;
  std::set<std::array<uint8_t, 16>> matched;

  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override {
    {
      std::lock_guard<std::mutex> lock(mutex);
      frtps::GUID_t g = frtps::iHandle2GUID(s.last_subscription_handle);
      if (s.current_count_change > 0) {
        matched.insert(guidBytes(g));
      } else if (s.current_count_change < 0) {
        matched.erase(guidBytes(g));
      }
    }
    cv.notify_all();
  }
};

WriterBase::WriterBase(std::shared_ptr<NodeImpl> node, const std::string& dds_topic,
                       fdds::TopicDataType* type, const Qos& qos, bool generic)
    : impl_(std::make_unique<Impl>()) {
  impl_->node = std::move(node);
  impl_->dds_topic = dds_topic;
  impl_->topic = impl_->node->acquireTopic(dds_topic, type, generic);
  impl_->writer = impl_->node->publisher->create_datawriter(
      impl_->topic, writerQos(qos, impl_->node->publisher->get_default_datawriter_qos()),
      impl_.get(), fdds::StatusMask::publication_matched());
  if (impl_->writer == nullptr) {
    impl_->node->releaseTopic(impl_->topic);
    throw std::runtime_error("cannot create writer on " + dds_topic);
  }
  impl_->node->addEndpoint(guidBytes(impl_->writer->guid()), true);
}

WriterBase::~WriterBase() {
  impl_->node->removeEndpoint(guidBytes(impl_->writer->guid()), true);
  impl_->writer->set_listener(nullptr);
  impl_->node->publisher->delete_datawriter(impl_->writer);
  impl_->node->releaseTopic(impl_->topic);
}

bool WriterBase::write(void* sample, const SampleId* related, SampleId* assigned) {
  if (related == nullptr && assigned == nullptr) return impl_->writer->write(sample);
  frtps::WriteParams params;
  if (related != nullptr) params.related_sample_identity(fromSampleId(*related));
  const bool ok = impl_->writer->write(sample, params);
  if (ok && assigned != nullptr) *assigned = toSampleId(params.sample_identity());
  return ok;
}

int WriterBase::matchedReaders() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return static_cast<int>(impl_->matched.size());
}

bool WriterBase::waitForReaders(int n, std::chrono::nanoseconds timeout) const {
  std::unique_lock<std::mutex> lock(impl_->mutex);
  return impl_->cv.wait_for(lock, timeout,
                            [&] { return static_cast<int>(impl_->matched.size()) >= n; });
}

bool WriterBase::isMatched(const std::array<uint8_t, 16>& reader_guid) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->matched.count(reader_guid) > 0;
}

bool WriterBase::waitForAcknowledgments(std::chrono::nanoseconds timeout) const {
  return impl_->writer->wait_for_acknowledgments(toDuration(timeout)) == ReturnCode_t::RETCODE_OK;
}

std::array<uint8_t, 16> WriterBase::guid() const { return guidBytes(impl_->writer->guid()); }
const std::string& WriterBase::ddsTopic() const { return impl_->dds_topic; }

// ------------------------------------------------------------------ reader

struct ReaderBase::Impl : public fdds::DataReaderListener {
  std::shared_ptr<NodeImpl> node;
  std::string dds_topic;
  fdds::Topic* topic = nullptr;
  fdds::DataReader* reader = nullptr;
  uint64_t handler_id = 0;
  std::atomic<bool> enabled{false};
  std::function<void()> on_listener;  // when callbacks run directly on the listener thread
  mutable std::mutex mutex;
  mutable std::condition_variable cv;
  int matched = 0;
  uint64_t data_events = 0;

  std::mutex listener_mutex;  // held while a listener-thread callback runs

  void on_data_available(fdds::DataReader*) override {
    {
      std::lock_guard<std::mutex> lock(mutex);
      ++data_events;
    }
    cv.notify_all();
    std::lock_guard<std::mutex> guard(listener_mutex);
    if (!enabled.load()) return;  // enable() dispatches whatever arrived before
    if (on_listener) {
      on_listener();
    } else if (handler_id != 0 && !node->tryRunInline(handler_id)) {
      node->notify(handler_id);
    }
  }
  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& s) override {
    {
      std::lock_guard<std::mutex> lock(mutex);
      matched = s.current_count;
    }
    cv.notify_all();
  }
};

ReaderBase::ReaderBase(std::shared_ptr<NodeImpl> node, const std::string& dds_topic,
                       fdds::TopicDataType* type, const Qos& qos, bool generic,
                       std::function<void()> on_data, bool on_listener_thread)
    : impl_(std::make_unique<Impl>()) {
  impl_->node = std::move(node);
  impl_->dds_topic = dds_topic;
  if (on_data) {
    if (on_listener_thread) {
      impl_->on_listener = std::move(on_data);
    } else {
      impl_->handler_id = impl_->node->addHandler(std::move(on_data));
    }
  }
  impl_->topic = impl_->node->acquireTopic(dds_topic, type, generic);
  impl_->reader = impl_->node->subscriber->create_datareader(
      impl_->topic, readerQos(qos, impl_->node->subscriber->get_default_datareader_qos()),
      impl_.get(), fdds::StatusMask::data_available() << fdds::StatusMask::subscription_matched());
  if (impl_->reader == nullptr) {
    impl_->node->releaseTopic(impl_->topic);
    if (impl_->handler_id != 0) impl_->node->removeHandler(impl_->handler_id);
    throw std::runtime_error("cannot create reader on " + dds_topic);
  }
  impl_->node->addEndpoint(guidBytes(impl_->reader->guid()), false);
}

void ReaderBase::disable() {
  std::lock_guard<std::mutex> guard(impl_->listener_mutex);
  impl_->enabled.store(false);
}

void ReaderBase::enable() {
  std::lock_guard<std::mutex> guard(impl_->listener_mutex);
  impl_->enabled.store(true);
  // Samples that arrived before (e.g. transient local history) are dispatched now.
  if (impl_->on_listener) {
    impl_->on_listener();
  } else if (impl_->handler_id != 0) {
    impl_->node->notify(impl_->handler_id);
  }
}

ReaderBase::~ReaderBase() {
  disable();
  impl_->node->removeEndpoint(guidBytes(impl_->reader->guid()), false);
  impl_->reader->set_listener(nullptr);
  if (impl_->handler_id != 0) impl_->node->removeHandler(impl_->handler_id);
  impl_->node->subscriber->delete_datareader(impl_->reader);
  impl_->node->releaseTopic(impl_->topic);
}

bool ReaderBase::take(void* sample, MessageInfo* info, SampleId* id, SampleId* related) {
  fdds::SampleInfo si;
  while (impl_->reader->take_next_sample(sample, &si) == ReturnCode_t::RETCODE_OK) {
    if (!si.valid_data) continue;
    if (info != nullptr) {
      info->source_timestamp_ns = si.source_timestamp.to_ns();
      info->reception_timestamp_ns = si.reception_timestamp.to_ns();
    }
    if (id != nullptr) *id = toSampleId(si.sample_identity);
    if (related != nullptr) *related = toSampleId(si.related_sample_identity);
    return true;
  }
  return false;
}

int ReaderBase::matchedWriters() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->matched;
}

bool ReaderBase::waitForWriters(int n, std::chrono::nanoseconds timeout) const {
  std::unique_lock<std::mutex> lock(impl_->mutex);
  return impl_->cv.wait_for(lock, timeout, [&] { return impl_->matched >= n; });
}

bool ReaderBase::waitForData(std::chrono::nanoseconds timeout) {
  if (impl_->reader->get_unread_count() > 0) return true;
  std::unique_lock<std::mutex> lock(impl_->mutex);
  const uint64_t seen = impl_->data_events;
  impl_->cv.wait_for(lock, timeout, [&] {
    return impl_->data_events != seen || impl_->reader->get_unread_count() > 0;
  });
  return impl_->reader->get_unread_count() > 0;
}

std::array<uint8_t, 16> ReaderBase::guid() const { return guidBytes(impl_->reader->guid()); }
const std::string& ReaderBase::ddsTopic() const { return impl_->dds_topic; }

std::string resolveTopic(const Node& node, const std::string& name) { return node.resolve(name); }

}  // namespace detail

}  // namespace pronk::services
