// diag_learner: how well does the identified H predict the plant? Identifies H at
// alpha = 0, takes the first learning step dalpha = L E_0 and runs the plant at
// s * dalpha for several scales s, printing the actual vs predicted output change
// and the MAE (per state) -- the measurement behind docs/learner.md "Why".
//
//   diag_learner --plan plan.json --config learner.yaml [--sim-config FILE] [--workers 2]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "pronk/common/plan.hpp"
#include "pronk/learner/config.hpp"
#include "pronk/learner/learning.hpp"
#include "pronk/learner/sim_plant.hpp"

using namespace pronk;
using namespace pronk::learner;

int main(int argc, char** argv) {
  std::string plan_file, cfg_file,
      sim_file = std::string(PRONK_SOURCE_DIR) + "/sim/config/default.yaml";
  int workers = 2;
  std::string weights_file;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string f = argv[i];
    if (f == "--plan")
      plan_file = argv[i + 1];
    else if (f == "--config")
      cfg_file = argv[i + 1];
    else if (f == "--sim-config")
      sim_file = argv[i + 1];
    else if (f == "--workers")
      workers = std::stoi(argv[i + 1]);
    else if (f == "--weights")
      weights_file = argv[i + 1];
    else {
      std::fprintf(stderr, "unknown %s\n", f.c_str());
      return 2;
    }
  }
  const Plan plan = readPlanFile(plan_file);
  const FilcConfig cfg = loadFilcConfig(cfg_file);
  sim::SimConfig sc = sim::loadSimConfig(sim_file);
  sc.outputs.point = cfg.output_point == "com" ? sim::OutputConfig::Point::kCenterOfMass
                                               : sim::OutputConfig::Point::kTrunkOrigin;
  const FilcProblem p(plan, cfg);
  auto plant = makeSimEpisodicPlant(sc, workers);
  const char* names[6] = {"x", "z", "pitch", "xd", "zd", "pitch_rate"};
  if (!weights_file.empty()) {
    // Evaluate the given weights: error per instance and state.
    const WeightsFile w = loadWeights(weights_file);
    EpisodeSpec s;
    s.x0 = p.initialState();
    s.profile = p.profile(w.alpha);
    s.output_times_s = p.outputTimes();
    s.duration_s = p.duration();
    const PlantResult r = plant->run(s);
    const Eigen::VectorXd E = p.reference() - p.stack(r.outputs);
    std::printf("mae %.4f cot %.3f status %s\n", meanAbsoluteError(E), r.cot, r.status.c_str());
    for (int k = 0; k < p.numInstances(); ++k) {
      std::printf("node %3d:", p.nodes()[k]);
      for (int st = 0; st < 6; ++st) std::printf(" %s %+.4f", names[st], E(6 * k + st));
      std::printf("\n");
    }
    // Smoothness probe: outputs along a fixed direction around the weights.
    Eigen::VectorXd v(p.numColumns());
    for (int i = 0; i < v.size(); ++i) v(i) = std::sin(1.0 + 7.3 * i);
    v /= v.cwiseAbs().maxCoeff();
    std::vector<EpisodeSpec> specs;
    const double step = std::getenv("PROBE_STEP") ? std::atof(std::getenv("PROBE_STEP")) : 1e-3;
    for (int k = -5; k <= 5; ++k) {
      EpisodeSpec q = s;
      q.profile = p.profile(w.alpha + (k * step) * v);
      specs.push_back(q);
    }
    const auto rs = plant->runBatch(specs);
    for (int k = -5; k <= 5; ++k) {
      const Eigen::VectorXd Ek =
          p.reference() - p.stack(rs[static_cast<std::size_t>(k + 5)].outputs);
      std::printf("t %+.4f mae %.5f", k * step, meanAbsoluteError(Ek));
      for (int i : {2, 5, 8, 11, 14, 17}) std::printf(" %+.5f", Ek(i));
      std::printf("\n");
    }
    return 0;
  }
  const LiftedModel m = identifyLiftedModel(p, *plant);
  const Eigen::MatrixXd L = learningGain(p, m);
  const Eigen::VectorXd E0 = p.reference() - m.d;
  const Eigen::VectorXd da = L * E0;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(m.H);
  std::printf("H singular values:");
  for (int i = 0; i < svd.singularValues().size(); ++i)
    std::printf(" %.3g", svd.singularValues()(i));
  std::printf("\nmae0 %.4f  |dalpha|_inf %.3f N m s  predicted mae after full step %.4f\n",
              meanAbsoluteError(E0), da.cwiseAbs().maxCoeff(), meanAbsoluteError(E0 - m.H * da));
  std::printf("per-state |E0| (mean over instances):");
  for (int s = 0; s < 6; ++s) {
    double a = 0;
    for (int k = 0; k < p.numInstances(); ++k) a += std::abs(E0(6 * k + s));
    std::printf(" %s %.3f", names[s], a / p.numInstances());
  }
  std::printf("\n");
  std::vector<EpisodeSpec> specs;
  const double scales[] = {0.05, 0.1, 0.25, 0.5, 1.0};
  for (double sc_ : scales) {
    EpisodeSpec s;
    s.x0 = p.initialState();
    s.profile = p.profile(sc_ * da);
    s.output_times_s = p.outputTimes();
    s.duration_s = p.duration();
    specs.push_back(s);
  }
  const auto res = plant->runBatch(specs);
  for (std::size_t i = 0; i < res.size(); ++i) {
    if (!res[i].ok) {
      std::printf("scale %.2f: %s\n", scales[i], res[i].status.c_str());
      continue;
    }
    const Eigen::VectorXd Y = p.stack(res[i].outputs);
    const Eigen::VectorXd dY = Y - m.d, pred = m.H * (scales[i] * da);
    std::printf("scale %.2f: mae %.4f (predicted %.4f)  |dY - H da| / |H da| = %.3f\n", scales[i],
                meanAbsoluteError(p.reference() - Y), meanAbsoluteError(p.reference() - m.d - pred),
                (dY - pred).norm() / pred.norm());
  }
  return 0;
}
