#include "pronk/learner/metered_plant.hpp"

#include <cstdio>
#include <ctime>

namespace pronk::learner {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

double processCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

MeteredEpisodicPlant::MeteredEpisodicPlant(EpisodicPlant& inner, const std::string& first_phase)
    : inner_(inner) {
  setPhase(first_phase);
}

void MeteredEpisodicPlant::setPhase(const std::string& name) {
  for (std::size_t i = 0; i < phases_.size(); ++i) {
    if (phases_[i].name == name) {
      current_ = i;
      return;
    }
  }
  phases_.push_back(PhaseStats{name});
  current_ = phases_.size() - 1;
}

PhaseStats& MeteredEpisodicPlant::current() { return phases_[current_]; }

const PhaseStats* MeteredEpisodicPlant::phase(const std::string& name) const {
  for (const auto& p : phases_)
    if (p.name == name) return &p;
  return nullptr;
}

PhaseStats MeteredEpisodicPlant::total() const {
  PhaseStats t{"total"};
  for (const auto& p : phases_) {
    t.calls += p.calls;
    t.episodes += p.episodes;
    t.wall_s += p.wall_s;
    t.cpu_s += p.cpu_s;
  }
  return t;
}

PlantResult MeteredEpisodicPlant::run(const EpisodeSpec& spec) {
  const auto t0 = Clock::now();
  const double c0 = processCpuSeconds();
  PlantResult r = inner_.run(spec);
  PhaseStats& p = current();
  p.calls += 1;
  p.episodes += 1;
  p.wall_s += since(t0);
  p.cpu_s += processCpuSeconds() - c0;
  return r;
}

std::vector<PlantResult> MeteredEpisodicPlant::runBatch(const std::vector<EpisodeSpec>& specs) {
  const auto t0 = Clock::now();
  const double c0 = processCpuSeconds();
  std::vector<PlantResult> r = inner_.runBatch(specs);
  PhaseStats& p = current();
  p.calls += 1;
  p.episodes += static_cast<int>(specs.size());
  p.wall_s += since(t0);
  p.cpu_s += processCpuSeconds() - c0;
  return r;
}

std::string formatPhaseTable(const std::vector<PhaseStats>& phases, double run_wall_s,
                             double run_cpu_s) {
  std::string out;
  char buf[200];
  std::snprintf(buf, sizeof buf, "%-22s %8s %9s %9s %10s %11s %10s\n", "phase", "episodes",
                "wall_s", "cpu_s", "episodes/s", "wall_ms/ep", "cpu_ms/ep");
  out += buf;
  PhaseStats t{"plant total"};
  auto line = [&](const PhaseStats& p) {
    std::snprintf(buf, sizeof buf, "%-22s %8d %9.3f %9.3f %10.1f %11.2f %10.2f\n", p.name.c_str(),
                  p.episodes, p.wall_s, p.cpu_s, p.episodesPerSecond(),
                  p.episodes > 0 ? 1e3 * p.wall_s / p.episodes : 0.0,
                  p.episodes > 0 ? 1e3 * p.cpu_s / p.episodes : 0.0);
    out += buf;
  };
  for (const auto& p : phases) {
    line(p);
    t.calls += p.calls;
    t.episodes += p.episodes;
    t.wall_s += p.wall_s;
    t.cpu_s += p.cpu_s;
  }
  line(t);
  if (run_wall_s > 0.0) {
    std::snprintf(buf, sizeof buf, "%-22s %8s %9.3f %9.3f\n", "learner (outside plant)", "-",
                  run_wall_s - t.wall_s, run_cpu_s - t.cpu_s);
    out += buf;
    std::snprintf(buf, sizeof buf, "%-22s %8d %9.3f %9.3f %10.1f\n", "run", t.episodes, run_wall_s,
                  run_cpu_s, run_wall_s > 0 ? t.episodes / run_wall_s : 0.0);
    out += buf;
  }
  return out;
}

}  // namespace pronk::learner
