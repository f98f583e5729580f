// Fast DDS backend: the service client core (request writer, reply reader, pending calls).
#include "dds_impl.hpp"

namespace pronk::services {

namespace detail {

// ------------------------------------------------------------------ client core

struct ClientCore::Impl {
  std::shared_ptr<NodeImpl> node;
  std::string name;
  std::function<void*()> make_res;
  std::function<void(void*)> free_res;
  std::unique_ptr<WriterBase> writer;
  std::unique_ptr<ReaderBase> reader;
  std::mutex mutex;
  // One condition per call: a reply wakes only its own caller, not every caller waiting on this
  // client (the episodic learner keeps several calls outstanding per worker).
  struct Pending {
    void* response = nullptr;
    bool done = false;
    std::condition_variable cv;
  };
  std::map<int64_t, Pending*> pending;
  std::mutex send_mutex;

  void onReply() {
    for (;;) {
      void* res = make_res();
      SampleId id, related;
      if (!reader->take(res, nullptr, &id, &related)) {
        free_res(res);
        return;
      }
      std::lock_guard<std::mutex> lock(mutex);
      auto it = pending.end();
      if (related.guid == writer->guid()) it = pending.find(related.sequence_number);
      if (it == pending.end() || it->second->done) {
        free_res(res);  // reply to another client or to a timed-out call
        continue;
      }
      it->second->response = res;
      it->second->done = true;
      it->second->cv.notify_one();
    }
  }
};

ClientCore::ClientCore(std::shared_ptr<NodeImpl> node, const std::string& fq_name,
                       fdds::TopicDataType* req_type, fdds::TopicDataType* res_type,
                       std::function<void*()> make_res, std::function<void(void*)> free_res)
    : impl_(std::make_unique<Impl>()) {
  impl_->node = std::move(node);
  impl_->name = fq_name;
  impl_->make_res = std::move(make_res);
  impl_->free_res = std::move(free_res);
  impl_->writer = std::make_unique<WriterBase>(impl_->node, serviceRequestToDds(fq_name), req_type,
                                               Qos::Services(), false);
  Impl* raw = impl_.get();
  impl_->reader = std::make_unique<ReaderBase>(
      impl_->node, serviceReplyToDds(fq_name), res_type, Qos::Services(), false,
      [raw] { raw->onReply(); },
      /*on_listener_thread=*/true);
  impl_->reader->enable();
}

ClientCore::~ClientCore() {
  impl_->reader->disable();  // waits for an in-flight onReply
  impl_->reader.reset();
  impl_->writer.reset();
  std::lock_guard<std::mutex> lock(impl_->mutex);
  for (auto& kv : impl_->pending) {
    if (kv.second->response != nullptr) impl_->free_res(kv.second->response);
  }
}

bool ClientCore::waitForService(std::chrono::nanoseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  if (!impl_->writer->waitForReaders(1, timeout)) return false;
  const auto left = deadline - std::chrono::steady_clock::now();
  return impl_->reader->waitForWriters(1,
                                       std::max(left, std::chrono::steady_clock::duration::zero()));
}

bool ClientCore::call(void* request, void* out, std::function<void(void*, void*)> move_into,
                      std::chrono::nanoseconds timeout, const std::function<bool()>& abort) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  if (!waitForService(timeout)) return false;
  Impl::Pending p;
  SampleId related;
  related.guid = impl_->reader->guid();  // rmw_fastrtps: reply reader GUID in related identity
  related.sequence_number = static_cast<int64_t>(0xffffffff00000000ULL);  // unknown() = {-1, 0}
  {
    // Register under the lock before the reply can arrive: hold `mutex` across the write.
    // `send_mutex` only covers the write: concurrent calls wait for their replies in parallel.
    std::unique_lock<std::mutex> send_lock(impl_->send_mutex);
    std::unique_lock<std::mutex> lock(impl_->mutex);
    SampleId assigned;
    if (!impl_->writer->write(request, &related, &assigned)) return false;
    impl_->pending[assigned.sequence_number] = &p;
    send_lock.unlock();
    bool ok = false;
    if (!abort) {
      ok = p.cv.wait_until(lock, deadline, [&] { return p.done; });
    } else {  // poll `abort` every 20 ms while waiting
      while (!(ok = p.done) && std::chrono::steady_clock::now() < deadline && !abort()) {
        p.cv.wait_until(
            lock,
            std::min(deadline, std::chrono::steady_clock::now() + std::chrono::milliseconds(20)),
            [&] { return p.done; });
      }
    }
    impl_->pending.erase(assigned.sequence_number);
    if (!ok) return false;
  }
  move_into(out, p.response);
  impl_->free_res(p.response);
  return true;
}

}  // namespace detail

}  // namespace pronk::services
