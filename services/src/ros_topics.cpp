#include "pronk/services/ros_topics.hpp"

#include <urdf_parser/urdf_parser.h>

#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "pronk/common/data_dir.hpp"
#include "pronk/msgs/all.hpp"
#include "pronk/services/time.hpp"

namespace pronk::services {

// Relative to the data root, so an installed node finds the model next to itself.
std::string defaultUrdfFile() { return pronk::dataPath("sim/models/ego.urdf"); }

const std::array<std::string, kNumJoints>& urdfJointNames() {
  static const std::array<std::string, kNumJoints> names = [] {
    std::array<std::string, kNumJoints> n;
    for (int j = 0; j < kNumJoints; ++j) n[j] = jointNames()[j] + "_joint";
    return n;
  }();
  return names;
}

struct RosTopics::Impl {
  RosTopicsOptions options;
  std::shared_ptr<Publisher<sensor_msgs::msg::JointState>> joint_states;
  std::shared_ptr<Publisher<tf2_msgs::msg::TFMessage>> tf, tf_static;
  std::shared_ptr<Publisher<std_msgs::msg::String>> robot_description;
  std::shared_ptr<Publisher<diagnostic_msgs::msg::DiagnosticArray>> diagnostics;
  sensor_msgs::msg::JointState js;  // names and sizes set once, values overwritten per sample
  tf2_msgs::msg::TFMessage tf_msg;
};

namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("urdf_file: cannot read '" + path + "'");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The URDF's fixed joints as static transforms parent -> child.
tf2_msgs::msg::TFMessage fixedJoints(const urdf::ModelInterface& m, std::int64_t stamp_ns) {
  tf2_msgs::msg::TFMessage out;
  for (const auto& [name, j] : m.joints_) {
    if (!j || j->type != urdf::Joint::FIXED) continue;
    geometry_msgs::msg::TransformStamped t;
    t.header().stamp(toTimeMsg(stamp_ns));
    t.header().frame_id(j->parent_link_name);
    t.child_frame_id(j->child_link_name);
    const urdf::Pose& p = j->parent_to_joint_origin_transform;
    t.transform().translation().x(p.position.x);
    t.transform().translation().y(p.position.y);
    t.transform().translation().z(p.position.z);
    t.transform().rotation().x(p.rotation.x);
    t.transform().rotation().y(p.rotation.y);
    t.transform().rotation().z(p.rotation.z);
    t.transform().rotation().w(p.rotation.w);
    out.transforms().push_back(t);
  }
  return out;
}

}  // namespace

RosTopics::RosTopics(const Node& node, const RosTopicsOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& im = *impl_;
  im.options = options;
  if (im.options.urdf_file.empty()) im.options.urdf_file = defaultUrdfFile();
  const std::string urdf = readFile(im.options.urdf_file);
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf);
  if (!model)
    throw std::invalid_argument("urdf_file: '" + im.options.urdf_file + "' is not a valid URDF");
  for (const std::string& n : urdfJointNames())
    if (!model->getJoint(n))
      throw std::invalid_argument("urdf_file: '" + im.options.urdf_file + "' has no joint '" + n +
                                  "'");
  if (!model->getLink(im.options.base_frame))
    throw std::invalid_argument("urdf_file: '" + im.options.urdf_file + "' has no link '" +
                                im.options.base_frame + "'");
  im.joint_states =
      node.createPublisher<sensor_msgs::msg::JointState>(ros_topic::kJointStates, Qos::Default());
  im.tf = node.createPublisher<tf2_msgs::msg::TFMessage>(ros_topic::kTf, Qos::Default());
  im.tf_static =
      node.createPublisher<tf2_msgs::msg::TFMessage>(ros_topic::kTfStatic, Qos::Latched());
  im.robot_description =
      node.createPublisher<std_msgs::msg::String>(ros_topic::kRobotDescription, Qos::Latched());
  im.diagnostics = node.createPublisher<diagnostic_msgs::msg::DiagnosticArray>(
      ros_topic::kDiagnostics, Qos::Default());
  std_msgs::msg::String d;
  d.data(urdf);
  im.robot_description->publish(d);
  im.tf_static->publish(fixedJoints(*model, nowNs()));
  for (const std::string& n : urdfJointNames()) im.js.name().push_back(n);
  im.js.header().frame_id("");
  im.js.position().resize(kNumJoints);
  im.js.velocity().resize(kNumJoints);
  im.js.effort().resize(kNumJoints);
  im.tf_msg.transforms().resize(1);
  im.tf_msg.transforms()[0].header().frame_id(im.options.odom_frame);
  im.tf_msg.transforms()[0].child_frame_id(im.options.base_frame);
}

RosTopics::~RosTopics() = default;

void RosTopics::publishJointState(const PlantJointState& s, std::int64_t stamp_ns) {
  Impl& im = *impl_;
  im.js.header().stamp(toTimeMsg(stamp_ns));
  for (int j = 0; j < kNumJoints; ++j) {
    const auto i = static_cast<std::size_t>(j);
    im.js.position()[i] = s.q_rad[i];
    im.js.velocity()[i] = s.qd_rad_s[i];
    im.js.effort()[i] = s.tau_Nm[i];
  }
  im.joint_states->publish(im.js);
}

void RosTopics::publishBase(const PlantBaseState& s, std::int64_t stamp_ns) {
  Impl& im = *impl_;
  geometry_msgs::msg::TransformStamped& t = im.tf_msg.transforms()[0];
  t.header().stamp(toTimeMsg(stamp_ns));
  t.transform().translation().x(s.position_m[0]);
  t.transform().translation().y(s.position_m[1]);
  t.transform().translation().z(s.position_m[2]);
  t.transform().rotation().x(s.orientation_xyzw[0]);
  t.transform().rotation().y(s.orientation_xyzw[1]);
  t.transform().rotation().z(s.orientation_xyzw[2]);
  t.transform().rotation().w(s.orientation_xyzw[3]);
  im.tf->publish(im.tf_msg);
}

void RosTopics::publishDiagnostics(const pronk_msgs::msg::Diagnostics& d) {
  diagnostic_msgs::msg::DiagnosticArray a;
  a.header().stamp(d.stamp());
  diagnostic_msgs::msg::DiagnosticStatus st;
  st.level(d.level());  // LEVEL_OK/WARN/ERROR/STALE = OK/WARN/ERROR/STALE (0..3)
  st.name("pronk/" + d.component_name());
  st.message(d.message());
  st.hardware_id(d.component_name());
  for (const auto& v : d.values()) {
    diagnostic_msgs::msg::KeyValue k;
    k.key(v.key());
    k.value(v.value());
    st.values().push_back(k);
  }
  a.status().push_back(st);
  impl_->diagnostics->publish(a);
}

}  // namespace pronk::services
