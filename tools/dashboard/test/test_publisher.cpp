// Test fixture for the dashboard test: publishes synthetic pronk_msgs traffic
// (joint states, base state, stride results, learning status, a latched plan)
// with the generated types and pronk::services's typed publishers, so the dashboard can be
// checked without the sim.
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>
#include <thread>

#include "pronk/common/cli.hpp"
#include "pronk/msgs/all.hpp"
#include "pronk/services/node.hpp"

namespace services = pronk::services;

namespace {

template <class M>
void stamp(M& m, double t) {
  m.stamp().sec(static_cast<int32_t>(std::floor(t)));
  m.stamp().nanosec(static_cast<uint32_t>((t - std::floor(t)) * 1e9));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Synthetic joint states, base state, strides, status and a plan for the dashboard.",
               "pronk_dashboard_test_publisher"};
  double duration_s = 10.0;
  app.add_option("duration_s", duration_s, "how long to publish [s]")
      ->check(pronk::cli::positiveUpTo(86400));
  if (auto rc = pronk::cli::parse(app, argc, argv)) return *rc;
  services::Node node("dashboard_test_publisher");
  auto w_joint = node.createPublisher<pronk_msgs::msg::JointState>("/pronk/joint_states",
                                                                   services::Qos::SensorData());
  auto w_base = node.createPublisher<pronk_msgs::msg::BaseState>("/pronk/base_state",
                                                                 services::Qos::SensorData());
  auto w_stride = node.createPublisher<pronk_msgs::msg::StrideResult>("/pronk/stride_result",
                                                                      services::Qos::Default());
  auto w_status = node.createPublisher<pronk_msgs::msg::LearningStatus>("/pronk/learning_status",
                                                                        services::Qos::Default());
  auto w_plan =
      node.createPublisher<pronk_msgs::msg::Plan>("/pronk/reference", services::Qos::Latched());

  // Reference: a hop of 0.4 m at 0.8 m/s with a 5 cm apex rise.
  const int n = 40;
  auto ref = [](double t, double* x, double* z) {
    *x = 0.8 * t;
    *z = 0.30 + 0.05 * std::sin(M_PI * std::fmod(t, 0.5) / 0.5);
  };
  pronk_msgs::msg::Plan plan;
  plan.format("pronk.plan/1");
  plan.case_name("elastic");
  plan.n_nodes(n);
  plan.h_s(0.5 / n);
  for (int k = 0; k <= n; ++k) {
    const double t = 0.5 * k / n;
    double x, z;
    ref(t, &x, &z);
    plan.t_s().push_back(t);
    for (double v : {x, z, 0.0, 0.8, 0.0, 0.0}) plan.x().push_back(v);
  }
  plan.cot(0.42);
  w_plan->publish(plan);

  const auto t0 = std::chrono::steady_clock::now();
  uint64_t seq = 0;
  uint32_t iteration = 0;
  double next_stride = 0.5;
  for (;;) {
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (t > duration_s) break;
    pronk_msgs::msg::JointState js;
    stamp(js, t);
    js.seq(seq);
    for (int j = 0; j < 12; ++j) {
      js.position()[j] = 0.8 * std::sin(2 * M_PI * 2 * t + j);
      js.effort()[j] = 10.0 * std::sin(2 * M_PI * 2 * t + 0.3 * j);
      js.spring_torque()[j] = -6.0 * std::sin(2 * M_PI * 2 * t + 0.3 * j + 0.5);
    }
    w_joint->publish(js);

    pronk_msgs::msg::BaseState bs;
    stamp(bs, t);
    double x, z;
    ref(std::fmod(t, 0.5), &x, &z);
    bs.sagittal_state()[0] = x + 0.02 * std::sin(7 * t);
    bs.sagittal_state()[1] = z - 0.01;
    bs.position()[0] = bs.sagittal_state()[0];
    bs.position()[2] = bs.sagittal_state()[1];
    w_base->publish(bs);

    if (t >= next_stride) {
      next_stride += 0.5;
      ++iteration;
      const double err = 0.05 / iteration;
      pronk_msgs::msg::StrideResult sr;
      stamp(sr, t);
      sr.iteration(iteration);
      sr.profile_id(iteration);
      for (int k = 0; k < 10; ++k) {
        const double tk = 0.05 * k;
        double rx, rz;
        ref(tk, &rx, &rz);
        sr.output_times_s().push_back(tk);
        for (double v : {rx + err, rz - err, 0.0, 0.8, 0.0, 0.0}) sr.outputs().push_back(v);
        for (double v : {rx, rz, 0.0, 0.8, 0.0, 0.0}) sr.reference().push_back(v);
      }
      sr.mae(err);
      sr.cot(0.4 + 0.1 / iteration);
      w_stride->publish(sr);

      pronk_msgs::msg::LearningStatus ls;
      stamp(ls, t);
      ls.mode("episodic");
      ls.state(pronk_msgs::msg::LearningStatus_Constants::STATE_RUNNING);
      ls.iteration(iteration);
      ls.max_iterations(150);
      ls.mae(err);
      ls.best_mae(err);
      ls.cot(sr.cot());
      ls.message("test publisher");
      w_status->publish(ls);
    }
    ++seq;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return 0;
}
