// DdsEpisodicPlant: learner::EpisodicPlant on the sim's episode services (pronk-sim-node episode),
// one Client per worker service (docs/learner.md, "DDS process").
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "pronk/learner/plant.hpp"
#include "pronk/msgs/all.hpp"
#include "pronk/services/runtime.hpp"
#include "pronk/sim/episode.hpp"

namespace pronk::learner {

/// Episode.srv output times are since the episode start, as the library's: one simulation per
/// episode, outputs exactly at the requested times, the detected touchdown comes back in the
/// reply.
///
/// In a batch (runBatch: an identification) each worker gets up to `in_flight` requests at a
/// time (one caller thread each): while it simulates one, the next already waits at its service,
/// so it does not idle for a reply's round trip. A single episode (run: an iteration) is called
/// from the caller's own thread on the first live worker, without the pool. Workers are watched
/// through the runtime's graph discovery (a worker leaves the graph when its participant lease
/// expires: `pronk-sim-node episode` announces 1 s). A lost worker's
/// calls are abandoned at once and their episodes re-dispatched to a live worker; a worker that
/// reappears rejoins. Episodes are deterministic, so the result does not depend on which worker
/// ran which episode.
class DdsEpisodicPlant final : public learner::EpisodicPlant {
 public:
  using EpisodeClient = services::Client<pronk::srv::Episode>;
  struct WorkerEvent {
    std::string worker, event;  // "lost" | "rejoined" | "timeout"
    double t_s;                 // since the plant was created (wall)
    double t_monotonic_s;       // CLOCK_MONOTONIC (steady_clock), comparable across processes
  };

  /// live[w]: worker w answered before the run (the others may join later). timeout: one call;
  /// no_worker_wait: how long a batch waits when every worker is lost before it fails.
  DdsEpisodicPlant(services::Node& node, std::vector<std::shared_ptr<EpisodeClient>> clients,
                   std::vector<std::string> service_names, std::vector<bool> live,
                   const sim::SimConfig& sim_cfg, std::chrono::nanoseconds timeout,
                   std::chrono::nanoseconds no_worker_wait, int in_flight);
  ~DdsEpisodicPlant() override;

  learner::PlantResult run(const learner::EpisodeSpec& spec) override;
  std::vector<learner::PlantResult> runBatch(
      const std::vector<learner::EpisodeSpec>& specs) override;
  int concurrency() const override { return static_cast<int>(clients_.size()); }

  /// The episode the last iteration ran (or reused): profile and result.
  FeedforwardProfile lastProfile() const {
    std::lock_guard<std::mutex> lock(last_mu_);
    return last_profile_;
  }
  learner::PlantResult lastResult() const {
    std::lock_guard<std::mutex> lock(last_mu_);
    return last_result_;
  }
  double lastTouchdown() const { return last_td_.load(); }
  double lastTakeoff() const { return last_to_.load(); }
  long calls() const { return calls_.load(); }
  long redispatched() const { return redispatched_.load(); }
  std::vector<std::string> liveWorkers() const;
  /// Sum over answered calls of the learner's call time (request sent .. reply taken, including
  /// the wait behind the worker's other request in flight) and of the worker's handler time.
  std::pair<double, double> callAndWorkerSeconds() const {
    std::lock_guard<std::mutex> lock(timing_mu_);
    return {call_s_, worker_s_};
  }
  /// Batches (runBatch: identification): per worker and batch, the handler time summed (busy)
  /// and the span from its first request sent to its last reply taken. busy / span is how much
  /// of a batch the workers simulated rather than waited for a request.
  std::pair<double, double> batchBusyAndSpanSeconds() const {
    std::lock_guard<std::mutex> lock(timing_mu_);
    return {batch_busy_s_, batch_span_s_};
  }
  /// The last batch (runBatch with more than one episode), per worker: first request sent and
  /// last reply taken (s since the batch started), handler time summed, episodes answered; and
  /// the batch's wall (start .. results back). Where a batch's time goes (bench_learner
  /// --h-repeat): start = the wake-up of the worker's first caller, wall - end = the tail.
  struct BatchTiming {
    double wall_s = 0.0;
    std::vector<double> first_send_s, last_reply_s, busy_s;
    std::vector<int> episodes;
  };
  BatchTiming lastBatchTiming() const {
    std::lock_guard<std::mutex> lock(timing_mu_);
    return last_batch_;
  }
  std::vector<WorkerEvent> events() const {
    std::lock_guard<std::mutex> lock(state_mu_);
    return events_;
  }

 private:
  using Clock = std::chrono::steady_clock;
  /// GUIDs of each worker's reply writers (rr/<name>Reply, Episode_Response) in the DDS graph.
  std::vector<std::set<std::string>> inGraph() const;
  void event(std::size_t w, const std::string& what);
  /// Polls the graph every 50 ms: a live worker whose reply writer (by GUID, so a restarted
  /// process under the same name is told apart) left it is lost; a lost one that is back (and
  /// matched) rejoins. A worker that timed out while in the graph is not used again.
  void monitor();
  struct Batch;
  /// in_flight_ callers per worker (a pool started with the plant) take the next queued episode
  /// while their worker is live; an episode whose worker was lost mid-call goes back to the
  /// queue. Results in input order. One batch at a time.
  std::vector<learner::PlantResult> dispatch(const std::vector<learner::EpisodeSpec>& specs);
  /// Pool thread `slot` (worker slot % workers): takes part in every batch that wants it.
  void caller(std::size_t slot);
  /// One caller's share of batch b on worker w (qmu_ held on entry and exit).
  void work(Batch& b, std::size_t w, std::unique_lock<std::mutex>& lock);
  static learner::PlantResult failed(const std::string& why);
  /// One call on worker w. *lost: the worker left the graph or timed out; the episode must be
  /// re-dispatched (the result is then meaningless). *handler_s: the worker's handler time of an
  /// answered call (unchanged without a reply).
  learner::PlantResult callOn(std::size_t w, const learner::EpisodeSpec& spec, bool* lost,
                              double* handler_s);
  std::string names(std::size_t w) const;

  services::Node& node_;
  std::vector<std::shared_ptr<EpisodeClient>> clients_;
  std::vector<std::string> service_names_;
  std::vector<std::atomic<bool>> live_;       // in the graph and not timed out
  std::vector<std::atomic<bool>> timed_out_;  // silent for a whole call timeout: not used again
  std::chrono::nanoseconds timeout_, no_worker_wait_;
  std::size_t in_flight_;  // outstanding calls per worker (--in-flight)
  Clock::time_point t0_;
  sim::JointArray kp_{}, kd_{}, q_ref_{};
  std::atomic<std::uint64_t> next_id_{1};
  std::atomic<long> calls_{0}, redispatched_{0};
  std::atomic<double> last_td_{-1.0}, last_to_{-1.0};
  mutable std::mutex last_mu_;
  FeedforwardProfile last_profile_;
  learner::PlantResult last_result_;
  mutable std::mutex timing_mu_;
  double call_s_ = 0.0, worker_s_ = 0.0, batch_busy_s_ = 0.0, batch_span_s_ = 0.0;
  BatchTiming last_batch_;
  mutable std::mutex state_mu_;
  std::condition_variable state_cv_;
  std::vector<WorkerEvent> events_;
  bool stop_ = false;
  std::thread monitor_;
  std::mutex dispatch_mu_;           // one batch at a time
  std::mutex qmu_;                   // the current batch and the pool's state
  std::condition_variable qcv_;      // callers: a new batch, an episode re-queued, batch finished
  std::condition_variable done_cv_;  // the dispatcher: the last caller left a finished batch
  Batch* batch_ = nullptr;
  std::uint64_t generation_ = 0;
  bool pool_stop_ = false;
  std::vector<std::thread> callers_;
};

}  // namespace pronk::learner
