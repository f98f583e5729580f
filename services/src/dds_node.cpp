// Fast DDS backend: the topic registry, a node's executor, writer / reader QoS and Node.
#include "dds_impl.hpp"

namespace pronk::services {

// ------------------------------------------------------------------ node impl

namespace detail {

namespace {
std::mutex g_registry_mutex;
std::map<fdds::DomainParticipant*, std::shared_ptr<TopicRegistry>> g_registries;
}  // namespace

void forgetRegistry(fdds::DomainParticipant* p) {
  std::lock_guard<std::mutex> lock(g_registry_mutex);
  g_registries.erase(p);
}

std::shared_ptr<TopicRegistry> registryFor(fdds::DomainParticipant* p) {
  std::lock_guard<std::mutex> lock(g_registry_mutex);
  auto& reg = g_registries[p];
  if (!reg) reg = std::make_shared<TopicRegistry>();
  return reg;
}

fdds::Topic* acquireTopicIn(TopicRegistry& reg, fdds::DomainParticipant* participant,
                            const std::string& dds_topic, fdds::TopicDataType* type, bool generic) {
  std::lock_guard<std::mutex> lock(reg.mutex);
  const std::string type_name = type->getName();
  auto t = reg.types.find(type_name);
  if (t == reg.types.end()) {
    // TypeSupport takes ownership: give it a fresh instance of the same type.
    fdds::TopicDataType* copy = nullptr;
    if (generic) {
      copy = makeSerializedType(type_name);
    } else if (const msgs::TypeInfo* info = msgs::findType(type_name)) {
      copy = newCountingType(info->create_type_support());
    } else {
      throw std::logic_error("type " + type_name + " is not a pronk message type");
    }
    fdds::TypeSupport support(copy);
    if (support.register_type(participant) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("cannot register type " + type_name);
    }
    t = reg.types.emplace(type_name, TopicRegistry::TypeEntry{support, generic}).first;
  } else if (t->second.generic != generic) {
    throw std::logic_error("type " + type_name +
                           " is used both typed and generic (serialized) in one process");
  }
  auto it = reg.topics.find(dds_topic);
  if (it != reg.topics.end()) {
    if (it->second.topic->get_type_name() != type_name) {
      throw std::invalid_argument("topic " + dds_topic + " already exists with type " +
                                  it->second.topic->get_type_name() + ", not " + type_name);
    }
    ++it->second.refs;
    return it->second.topic;
  }
  fdds::Topic* topic = participant->create_topic(dds_topic, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw std::runtime_error("cannot create topic " + dds_topic);
  reg.topics[dds_topic] = {topic, 1};
  return topic;
}

void releaseTopicIn(TopicRegistry& reg, fdds::DomainParticipant* participant, fdds::Topic* topic) {
  std::lock_guard<std::mutex> lock(reg.mutex);
  for (auto it = reg.topics.begin(); it != reg.topics.end(); ++it) {
    if (it->second.topic == topic) {
      if (--it->second.refs == 0) {
        participant->delete_topic(topic);
        reg.topics.erase(it);
      }
      return;
    }
  }
}

thread_local bool NodeImpl::t_dispatching = false;

std::shared_ptr<NodeImpl> nodeImpl(const Node& node) { return node.impl_; }
void logCallbackError(const std::shared_ptr<NodeImpl>& node, const std::string& what) {
  node->logger.error(what);
}

}  // namespace detail

// The policies both writers and readers take from `q` (reliability, durability, history, as in
// rmw), and the transport choices (memory policy, data sharing off) where `e`, loaded from the
// XML profile, still has Fast DDS's built-in value (the fields read are not written before).
template <class EntityQos>
void applyEndpointPolicies(const Qos& q, const EntityQos& builtin, EntityQos& e) {
  e.reliability().kind = q.reliability == Reliability::kReliable
                             ? fdds::RELIABLE_RELIABILITY_QOS
                             : fdds::BEST_EFFORT_RELIABILITY_QOS;
  e.durability().kind = q.durability == Durability::kTransientLocal
                            ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS
                            : fdds::VOLATILE_DURABILITY_QOS;
  e.history().kind =
      q.history == History::kKeepAll ? fdds::KEEP_ALL_HISTORY_QOS : fdds::KEEP_LAST_HISTORY_QOS;
  e.history().depth = q.history == History::kKeepAll ? 1 : q.depth;
  if (e.endpoint().history_memory_policy == builtin.endpoint().history_memory_policy)
    e.endpoint().history_memory_policy = frtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  if (e.data_sharing() == builtin.data_sharing()) e.data_sharing().off();
}

// Writer and reader QoS start from the XML default profile (FASTRTPS_DEFAULT_PROFILES_FILE, via
// the publisher's / subscriber's defaults). Reliability, durability and history always come from
// `q` (as in rmw); pronk's own transport-level choices (publish mode, data sharing, memory policy,
// heartbeat) apply only where the XML left Fast DDS's built-in default.
fdds::DataWriterQos writerQos(const Qos& q, const fdds::DataWriterQos& xml) {
  q.validate();
  const fdds::DataWriterQos& builtin = fdds::DATAWRITER_QOS_DEFAULT;
  fdds::DataWriterQos w = xml;
  applyEndpointPolicies(q, builtin, w);
  if (xml.publish_mode().kind == builtin.publish_mode().kind)
    w.publish_mode().kind = fdds::SYNCHRONOUS_PUBLISH_MODE;
  if (xml.reliable_writer_qos().times.heartbeatPeriod ==
      builtin.reliable_writer_qos().times.heartbeatPeriod)
    w.reliable_writer_qos().times.heartbeatPeriod = {0, 100000000};  // 100 ms
  applyOptionalPolicies(q, w);
  return w;
}
fdds::DataReaderQos readerQos(const Qos& q, const fdds::DataReaderQos& xml) {
  q.validate();
  const fdds::DataReaderQos& builtin = fdds::DATAREADER_QOS_DEFAULT;
  fdds::DataReaderQos r = xml;
  applyEndpointPolicies(q, builtin, r);
  applyOptionalPolicies(q, r);
  return r;
}

// ------------------------------------------------------------------ node

Node::Node(const std::string& name, const NodeOptions& options)
    : impl_(std::make_shared<detail::NodeImpl>()) {
  const std::string err = validateNodeName(name);
  if (!err.empty()) throw std::invalid_argument("invalid node name '" + name + "': " + err);
  // --ros-args of init(): the process default namespace for nodes left in "/", then the
  // __ns / __node rules (ros_args.hpp). Without init() nothing changes.
  const RosArgs& ros_args = globalRosArgs();
  std::string ns = options.namespace_.empty() ? "/" : options.namespace_;
  if (ns == "/") ns = processDefaultNamespace();
  ns = remappedNamespace(ros_args, name, ns);
  const std::string final_name = remappedNodeName(ros_args, name);
  if (ns != "/") {
    const std::string nerr = validateFullName(ns);
    if (!nerr.empty()) throw std::invalid_argument("invalid namespace '" + ns + "': " + nerr);
  }
  impl_->name = final_name;
  impl_->ns = ns;
  impl_->fq_name = (ns == "/" ? "" : ns) + "/" + final_name;
  impl_->logger = Logger(final_name);
  impl_->inline_dispatch = options.dispatch == Dispatch::kInline;
  ContextOptions context_options = options.context;
  if (ros_args.enclave && context_options.enclave == "/")
    context_options.enclave = *ros_args.enclave;
  impl_->context = Context::global(context_options);
  impl_->registry = detail::registryFor(impl_->context->participant());
  impl_->publisher = impl_->context->participant()->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  impl_->subscriber =
      impl_->context->participant()->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (impl_->publisher == nullptr || impl_->subscriber == nullptr) {
    throw std::runtime_error("cannot create DDS publisher/subscriber for node " + name);
  }
  impl_->discovery_id = impl_->context->discoveryInfo()->addNode(impl_->ns, impl_->name);
  detail::NodeImpl* raw = impl_.get();
  impl_->thread = std::thread([raw] { raw->run(); });
}

Node::~Node() = default;

const std::string& Node::name() const { return impl_->name; }
const std::string& Node::fullyQualifiedName() const { return impl_->fq_name; }
const std::string& Node::namespace_() const { return impl_->ns; }
const Logger& Node::logger() const { return impl_->logger; }
Context& Node::context() const { return *impl_->context; }
std::string Node::resolve(const std::string& name) const {
  return remapName(globalRosArgs(), resolveName(name, impl_->name, impl_->ns), impl_->name,
                   impl_->ns);
}

}  // namespace pronk::services
