#include "pronk/learner/plant.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <stdexcept>
#include <thread>

namespace pronk::learner {

std::array<double, kNumJoints> flightPdReference(const SagittalInput& q_rad,
                                                 const std::array<double, kNumJoints>& kp,
                                                 const std::array<double, kNumJoints>& spring_k,
                                                 const std::array<double, kNumJoints>& spring_rest,
                                                 const std::array<double, kNumJoints>& hold_q_ref) {
  std::array<double, kNumJoints> out = hold_q_ref;
  for (int j = 0; j < kNumJoints; ++j) {
    const int s = sagittalInputForJoint(j);
    const auto u = static_cast<std::size_t>(j);
    if (s < 0 || !(kp[u] > 0.0)) continue;
    const double q = q_rad[static_cast<std::size_t>(s)];
    out[u] = q + spring_k[u] / kp[u] * (q - spring_rest[u]);
  }
  return out;
}

std::vector<PlantResult> EpisodicPlant::runBatch(const std::vector<EpisodeSpec>& specs) {
  std::vector<PlantResult> out;
  out.reserve(specs.size());
  for (const auto& s : specs) out.push_back(run(s));
  return out;
}

ParallelEpisodicPlant::ParallelEpisodicPlant(const Factory& factory, int workers) {
  if (workers < 1) throw std::invalid_argument("ParallelEpisodicPlant: workers must be >= 1");
  for (int i = 0; i < workers; ++i) workers_.push_back(factory());
}

PlantResult ParallelEpisodicPlant::run(const EpisodeSpec& spec) {
  return workers_.front()->run(spec);
}

std::vector<PlantResult> ParallelEpisodicPlant::runBatch(const std::vector<EpisodeSpec>& specs) {
  std::vector<PlantResult> out(specs.size());
  if (workers_.size() == 1 || specs.size() <= 1) {
    for (std::size_t i = 0; i < specs.size(); ++i) out[i] = workers_.front()->run(specs[i]);
    return out;
  }
  // Dynamic scheduling: each worker pulls the next episode index.
  std::atomic<std::size_t> next{0};
  std::vector<std::exception_ptr> errors(workers_.size());
  std::vector<std::thread> threads;
  for (std::size_t w = 0; w < workers_.size(); ++w) {
    threads.emplace_back([&, w] {
      try {
        for (std::size_t i = next++; i < specs.size(); i = next++)
          out[i] = workers_[w]->run(specs[i]);
      } catch (...) {
        errors[w] = std::current_exception();
        next = specs.size();
      }
    });
  }
  for (auto& t : threads) t.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
  return out;
}

FeedforwardProfile shiftProfile(const FeedforwardProfile& p, double dt_s) {
  FeedforwardProfile q = p;
  for (double& m : q.means_s) m -= dt_s;
  q.t_touchdown_s -= dt_s;
  q.t_takeoff_s -= dt_s;
  if (q.nominal_dt_s > 0.0) {
    const double k_real = dt_s / q.nominal_dt_s;
    const long k = std::lround(k_real);
    if (std::abs(k_real - static_cast<double>(k)) > 1e-6) {
      throw std::invalid_argument("shiftProfile: shift is not a multiple of nominal_dt_s");
    }
    const auto drop =
        std::min<std::size_t>(static_cast<std::size_t>(std::max(0L, k)), q.nominal_Nm.size());
    q.nominal_Nm.erase(q.nominal_Nm.begin(),
                       q.nominal_Nm.begin() + static_cast<std::ptrdiff_t>(drop));
  }
  return q;
}

}  // namespace pronk::learner
