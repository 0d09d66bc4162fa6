#include "jointflow/svc/dds.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>

#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastdds/rtps/transport/test_UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <thread>

#include <pthread.h>
#include <csignal>

#include "jointflowPubSubTypes.h"
#include "jointflow/svc/deadline.hpp"
#include "jointflow/svc/process.hpp"
#include "jointflow/svc/shm_ports.hpp"

namespace jointflow::svc {
namespace {

constexpr int kMaxInstances = 256;  // joints / sensors per topic; Fast DDS defaults to 10
// How long a BEST_EFFORT writer's samples stay alive at exit for readers still to read them.
constexpr std::chrono::milliseconds kBestEffortGrace{500};
// After wait_for_readers, how long a BEST_EFFORT writer waits for the readers to match it too.
constexpr std::chrono::milliseconds kBestEffortMatchSettle{300};

struct TopicInfo {
  const char* name;
  const char* type;
  const char* wprof;
  const char* rprof;
};
const TopicInfo kTopics[] = {
    {"jointflow/imu", "jointflow::msg::ImuSample", "jointflow_imu_writer", "jointflow_imu_reader"},
    {"jointflow/params", "jointflow::msg::JointParameters", "jointflow_params_writer", "jointflow_params_reader"},
    {"jointflow/boundary", "jointflow::msg::JointParameters", "jointflow_boundary_writer", "jointflow_boundary_reader"},
    {"jointflow/angle", "jointflow::msg::JointAngle", "jointflow_angle_writer", "jointflow_angle_reader"},
    {"jointflow/progress", "jointflow::msg::Progress", "jointflow_progress_writer", "jointflow_progress_reader"},
    {"jointflow/imu_frame", "jointflow::msg::ImuFrame", "jointflow_imu_frame_writer", "jointflow_imu_frame_reader"},
    {"jointflow/command", "jointflow::msg::ZeroCommand", "jointflow_command_writer", "jointflow_command_reader"},
    {"jointflow/command_result", "jointflow::msg::CommandResult", "jointflow_command_result_writer",
     "jointflow_command_result_reader"},
    {"jointflow/angle_frame", "jointflow::msg::AngleFrame", "jointflow_angle_frame_writer",
     "jointflow_angle_frame_reader"},
};
static_assert(sizeof(kTopics) / sizeof(kTopics[0]) == kTopicCount, "one TopicInfo per TopicId");
const TopicInfo& info(TopicId t) { return kTopics[static_cast<int>(t)]; }

// Built-in QoS used when no XML profile is configured; deploy/jointflow-qos.xml has the same.
void builtin_history(TopicId t, dds::HistoryQosPolicy& h, dds::DurabilityQosPolicy& d,
                     dds::ResourceLimitsQosPolicy& rl) {
  rl.max_instances = kMaxInstances;
  switch (t) {
    case TopicId::Imu:       // per sensor, deep enough for lockstep's in-flight window
    case TopicId::Angle:
      h.kind = dds::KEEP_LAST_HISTORY_QOS;
      h.depth = 2000;
      d.kind = dds::VOLATILE_DURABILITY_QOS;
      rl.max_instances = 64;
      rl.max_samples_per_instance = 2000;
      rl.max_samples = 2000 * 64;  // Fast DDS requires >= instances x per instance
      break;
    case TopicId::ImuFrame:    // a frame holds a tick of every sensor
    case TopicId::AngleFrame: {  // 256 frames are >= 256 passes of the fusion
      // One instance (no key): the history is the whole topic's.
      const int depth = t == TopicId::ImuFrame ? 2000 : 256;
      h.kind = dds::KEEP_LAST_HISTORY_QOS;
      h.depth = depth;
      d.kind = dds::VOLATILE_DURABILITY_QOS;
      rl.max_instances = 1;
      rl.max_samples_per_instance = depth;
      rl.max_samples = depth;
      break;
    }
    case TopicId::Params:    // the newest parameters per joint, also for late joiners
    case TopicId::Progress:
      h.kind = dds::KEEP_LAST_HISTORY_QOS;
      h.depth = 1;
      d.kind = dds::TRANSIENT_LOCAL_DURABILITY_QOS;
      rl.max_samples_per_instance = 1;
      rl.max_samples = kMaxInstances;
      break;
    case TopicId::Boundary:  // every boundary, none lost (lockstep)
      h.kind = dds::KEEP_ALL_HISTORY_QOS;
      d.kind = dds::TRANSIENT_LOCAL_DURABILITY_QOS;
      rl.max_instances = 64;
      rl.max_samples_per_instance = 20000;
      rl.max_samples = 20000 * 64;
      break;
    case TopicId::Command:        // operator commands: VOLATILE, so a fusion started later never
    case TopicId::CommandResult:  // applies an old one. Answers: TRANSIENT_LOCAL, so a sender whose
                                  // reader the fusion matches late still gets its answer (by id)
      h.kind = dds::KEEP_LAST_HISTORY_QOS;
      h.depth = 64;
      d.kind = t == TopicId::Command ? dds::VOLATILE_DURABILITY_QOS : dds::TRANSIENT_LOCAL_DURABILITY_QOS;
      rl.max_instances = 64;
      rl.max_samples_per_instance = 64;
      rl.max_samples = 64 * 64;
      break;
  }
}

// The builtin security plugins, configured through participant properties (DDS Security 1.1
// names; Fast DDS 2.9 reads them at participant creation).
void add_security_properties(const LoadedConfig::Security& sec, dds::DomainParticipantQos& pq) {
  auto& props = pq.properties().properties();
  const auto add = [&](const std::string& k, const std::string& v) { props.emplace_back(k, v); };
  const auto file = [](const std::string& path) { return "file://" + path; };  // path is absolute
  add("dds.sec.auth.plugin", "builtin.PKI-DH");
  add("dds.sec.auth.builtin.PKI-DH.identity_ca", file(sec.identity_ca));
  add("dds.sec.auth.builtin.PKI-DH.identity_certificate", file(sec.identity_certificate));
  add("dds.sec.auth.builtin.PKI-DH.private_key", file(sec.private_key));
  add("dds.sec.access.plugin", "builtin.Access-Permissions");
  add("dds.sec.access.builtin.Access-Permissions.permissions_ca", file(sec.permissions_ca));
  add("dds.sec.access.builtin.Access-Permissions.governance", file(sec.governance));
  add("dds.sec.access.builtin.Access-Permissions.permissions", file(sec.permissions));
  add("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  if (!sec.log_file.empty()) {
    add("dds.sec.log.plugin", "builtin.DDS_LogTopic");
    add("dds.sec.log.builtin.DDS_LogTopic.logging_level", "DEBUG_LEVEL");
    add("dds.sec.log.builtin.DDS_LogTopic.log_file", sec.log_file);
  }
}

// dds.system_id: the DDS partition of every publisher and subscriber of this process. Endpoints
// match only when they share a partition, so two pipelines with different system ids on one
// domain do not exchange a single sample, while the topic names stay the same (recordings, tools
// and QoS profiles need no change). Why partitions and not topic prefixes: docs in
// deploy/README.md ("Several systems on one network"). "" keeps the default (empty) partition.
void apply_system_partition(const std::string& system_id, dds::PublisherQos& pq, dds::SubscriberQos& sq) {
  if (system_id.empty()) return;
  pq.partition().push_back(system_id.c_str());
  sq.partition().push_back(system_id.c_str());
}

// dds.discovery_server: this participant is a CLIENT of one Fast DDS discovery server, found at
// host:port, whose GUID prefix follows from its id (the same rule as fast-discovery-server -i and
// ROS_DISCOVERY_SERVER). Metatraffic then goes to the server only: no multicast, no initial peers.
void apply_discovery_server(const std::string& host, std::uint16_t port, std::uint32_t id,
                            dds::DomainParticipantQos& pq) {
  namespace rtps = eprosima::fastrtps::rtps;
  auto& dc = pq.wire_protocol().builtin.discovery_config;
  dc.discoveryProtocol = rtps::DiscoveryProtocol_t::CLIENT;
  rtps::RemoteServerAttributes server;
  rtps::Locator_t loc;
  rtps::IPLocator::setIPv4(loc, host);
  loc.port = port;
  server.metatrafficUnicastLocatorList.push_back(loc);
  rtps::get_server_client_default_guidPrefix(static_cast<int>(id), server.guidPrefix);
  dc.m_DiscoveryServers.clear();
  dc.m_DiscoveryServers.push_back(server);
}

// TEST ONLY: JOINTFLOW_TEST_UDP_LOSS_PERCENT=N (1..100) replaces every transport of the
// participant by Fast DDS' test UDPv4 transport, which drops N % of the datagrams it sends (every
// kind: data, heartbeats, acknacks, gaps, discovery), chosen at random. No shared memory then, so
// that all traffic crosses the lossy transport. For the lossy-link tests (this kernel has no
// netem); never set it in a deployment. Returns N (0 = not set); -1 for a bad value.
int apply_test_udp_loss(dds::DomainParticipantQos& pq) {
  const char* v = std::getenv("JOINTFLOW_TEST_UDP_LOSS_PERCENT");
  if (!v || !*v) return 0;
  char* end = nullptr;
  const long pct = std::strtol(v, &end, 10);
  if (*end || pct < 1 || pct > 100) return -1;
  auto t = std::make_shared<eprosima::fastdds::rtps::test_UDPv4TransportDescriptor>();
  t->percentageOfMessagesToDrop = static_cast<std::uint8_t>(pct);
  t->maxInitialPeersRange = 32;  // as jf_udp_loopback in deploy/jointflow-qos.xml
  pq.transport().use_builtin_transports = false;
  pq.transport().user_transports.clear();
  pq.transport().user_transports.push_back(t);
  return static_cast<int>(pct);
}

// Where Fast DDS 2.9 (boost.interprocess) keeps its shared-memory files on Linux.
constexpr const char* kShmDir = "/dev/shm";
// Participant ids tried for a participant without initial peers (multicast discovery): the ids of
// the localhost profiles' loopback transport (maxInitialPeersRange, deploy/jointflow-qos.xml).
constexpr int kParticipantIdsMulticast = 32;

bool uses_shm(const dds::DomainParticipantQos& pq) {
  if (pq.transport().use_builtin_transports) return true;  // SHM + UDPv4
  for (const auto& t : pq.transport().user_transports)
    if (std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(t)) return true;
  return false;
}

// How many participant ids other processes can discover: with unicast initial peers, the ids each
// non-SHM transport contacts per peer (maxInitialPeersRange; 4 for the builtin UDPv4).
int participant_id_limit(const dds::DomainParticipantQos& pq) {
  if (pq.wire_protocol().builtin.initialPeersList.empty()) return kParticipantIdsMulticast;
  std::uint32_t range = pq.transport().use_builtin_transports ? 4 : UINT32_MAX;
  for (const auto& t : pq.transport().user_transports)
    if (!std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(t))
      range = std::min(range, t->maxInitialPeersRange);
  return static_cast<int>(std::min<std::uint32_t>(range, kParticipantIdsMulticast));
}

// A participant with shared memory and no fixed participant id takes the lowest id whose SHM
// ports no killed process left behind (shm_ports.hpp: a writer that still holds such a port would
// push this process's data into it; eProsima/Fast-DDS#5469 and #4728). Fast DDS alone takes the
// lowest free id and reuses such a port.
void avoid_left_shm_ports(std::uint32_t domain, dds::DomainParticipantQos& pq) {
  if (!uses_shm(pq) || pq.wire_protocol().participant_id >= 0) return;
  const auto& p = pq.wire_protocol().port;
  const RtpsPortRule rule{p.portBase, p.domainIDGain, p.participantIDGain, p.offsetd1, p.offsetd3};
  const int limit = participant_id_limit(pq);
  const ParticipantIdChoice c =
      choose_participant_id(domain, rule, limit, [](std::uint32_t port) { return shm_port_state(kShmDir, port); });
  if (!c.left_behind.empty())
    spdlog::warn("DDS: shared-memory port(s) {} of domain {} were left by a process that did not exit "
                 "(SIGKILL, crash); not reusing them (writers may still send into them). "
                 "`fastdds shm clean` removes them once no DDS process of this host runs",
                 fmt::join(c.left_behind, ", "), domain);
  if (c.id < 0) {
    spdlog::warn("DDS: every participant id 0..{} of domain {} has a shared-memory port in {}: Fast DDS "
                 "picks one itself and may reuse a port left by a killed process", limit - 1, domain, kShmDir);
    return;
  }
  pq.wire_protocol().participant_id = c.id;
  spdlog::debug("DDS: participant id {} (SHM ports {} and {})", c.id, rule.meta_port(domain, c.id),
                rule.user_port(domain, c.id));
}

// Fast DDS's own threads must never run the stop-signal handler: a handler interrupting a
// shared-memory wait makes boost::interprocess throw (EINTR, "Interrupted system call") and
// terminates the process (seen in integration.double_signal.shm). Threads inherit the creating
// thread's signal mask, so SIGINT and SIGTERM are blocked while DDS entities (and with them their
// threads) are created, and the caller's mask is restored after: only the program's own threads
// take the signals. SIGALRM (the shutdown watchdog) stays deliverable everywhere.
class StopSignalsBlocked {
 public:
  StopSignalsBlocked() {
    sigset_t stop;
    sigemptyset(&stop);
    sigaddset(&stop, SIGINT);
    sigaddset(&stop, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &stop, &old_);
  }
  ~StopSignalsBlocked() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }
  StopSignalsBlocked(const StopSignalsBlocked&) = delete;
  StopSignalsBlocked& operator=(const StopSignalsBlocked&) = delete;

 private:
  sigset_t old_;
};

// dds.data_sharing: off unless asked for. Fast DDS 2.9's default is AUTO, which takes bounded
// types (the IMU frames) off the transports without saying so; see config.proto, data_sharing.
void set_data_sharing(bool on, dds::DataSharingQosPolicy& ds) {
  if (on) ds.automatic();
  else ds.off();
}

// KEEP_LAST `depth` per instance (dds.live_imu_depth), resource limits to match.
void bound_history(int depth, dds::HistoryQosPolicy& h, dds::ResourceLimitsQosPolicy& rl) {
  h.kind = dds::KEEP_LAST_HISTORY_QOS;
  h.depth = depth;
  rl.max_samples_per_instance = depth;
  rl.max_samples = depth * rl.max_instances;  // Fast DDS requires >= instances x per instance
}

}  // namespace

const char* topic_name(TopicId t) { return info(t).name; }
const char* writer_profile(TopicId t) { return info(t).wprof; }
const char* reader_profile(TopicId t) { return info(t).rprof; }

Result<std::unique_ptr<DdsNode>> DdsNode::create(const LoadedConfig& cfg, int domain_override,
                                                  const std::string& name) {
  std::unique_ptr<DdsNode> n(new DdsNode());
  auto* factory = dds::DomainParticipantFactory::get_instance();
  if (!cfg.profiles_file.empty()) {
    if (factory->load_XML_profiles_file(cfg.profiles_file) != ReturnCode_t::RETCODE_OK)
      return Status::invalid(cfg.path + ": dds.profiles_file: Fast DDS could not load '" +
                             cfg.profiles_file + "'");
    n->xml_ = true;
  }
  n->domain_ = domain_override >= 0 ? domain_override : cfg.pb.dds().domain_id();
  n->imu_best_effort_ = cfg.pb.dds().imu_best_effort();
  n->data_sharing_ = cfg.pb.dds().data_sharing();
  if (!cfg.lockstep()) {
    n->live_imu_depth_ = cfg.pb.dds().live_imu_depth() ? static_cast<int>(cfg.pb.dds().live_imu_depth()) : kLiveImuDepth;
    n->live_heartbeat_ms_ =
        cfg.pb.dds().live_heartbeat_ms() ? static_cast<int>(cfg.pb.dds().live_heartbeat_ms()) : kLiveHeartbeatMs;
  }
  auto failover = fitter_failover(cfg);
  if (!failover) return failover.status();
  n->failover_ = *failover;
  dds::DomainParticipantQos pq = factory->get_default_participant_qos();
  const auto& prof = cfg.pb.dds().participant_profile();
  if (!prof.empty()) {
    if (!n->xml_ || factory->get_participant_qos_from_profile(prof, pq) != ReturnCode_t::RETCODE_OK)
      return Status::invalid(cfg.path + ": dds.participant_profile: no participant profile '" + prof +
                             "' in '" + cfg.profiles_file + "'");
  }
  pq.name(name);
  apply_fitter_failover(n->failover_, name, pq);
  LoadedConfig::Security sec = cfg.security;
  if (const auto at = sec.log_file.find("{process}"); at != std::string::npos)
    sec.log_file.replace(at, 9, name);  // one log per process when they share a config
  if (sec.enabled) add_security_properties(sec, pq);
  const auto& d = cfg.pb.dds();
  if (!d.discovery_server().empty()) {
    const auto colon = d.discovery_server().rfind(':');  // validated at load: "a.b.c.d:port"
    apply_discovery_server(d.discovery_server().substr(0, colon),
                           static_cast<std::uint16_t>(std::stoul(d.discovery_server().substr(colon + 1))),
                           d.discovery_server_id(), pq);
    spdlog::info("DDS discovery: client of the discovery server {} (id {})", d.discovery_server(),
                 d.discovery_server_id());
  }
  if (const int loss = apply_test_udp_loss(pq); loss < 0)
    return Status::invalid("JOINTFLOW_TEST_UDP_LOSS_PERCENT: must be an integer 1..100 (test only)");
  else if (loss > 0)
    spdlog::warn("TEST ONLY: UDP transport dropping {} % of sent datagrams, no shared memory "
                 "(JOINTFLOW_TEST_UDP_LOSS_PERCENT)", loss);
  avoid_left_shm_ports(static_cast<std::uint32_t>(n->domain_), pq);
  {
    const StopSignalsBlocked no_signals_in_dds_threads;
    n->participant_ = factory->create_participant(n->domain_, pq);
  }
  if (!n->participant_) {
    if (cfg.security.enabled)
      return Status(StatusCode::Unavailable,
                    cfg.path + ": dds.security: Fast DDS refused the security setup. Check that the "
                    "certificate was signed by identity_ca and matches private_key, that governance and "
                    "permissions were signed by permissions_ca, and that the permissions grant this "
                    "certificate's subject exactly (openssl x509 -noout -subject -nameopt RFC2253" +
                    (sec.log_file.empty() ? "; set dds.security.log_file for details)"
                                          : "; details in " + sec.log_file + ")"));
    return Status(StatusCode::Unavailable, "cannot create DDS participant");
  }
  if (cfg.security.enabled) spdlog::info("DDS Security on (PKI-DH, Access-Permissions, AES-GCM-GMAC)");
  for (auto* t : {static_cast<dds::TopicDataType*>(new msg::ImuSamplePubSubType()),
                  static_cast<dds::TopicDataType*>(new msg::JointParametersPubSubType()),
                  static_cast<dds::TopicDataType*>(new msg::JointAnglePubSubType()),
                  static_cast<dds::TopicDataType*>(new msg::ProgressPubSubType()),
                  static_cast<dds::TopicDataType*>(new msg::ImuFramePubSubType()),
                  static_cast<dds::TopicDataType*>(new msg::ZeroCommandPubSubType()),
                  static_cast<dds::TopicDataType*>(new msg::CommandResultPubSubType()),
                  static_cast<dds::TopicDataType*>(new msg::AngleFramePubSubType())}) {
    dds::TypeSupport ts(t);
    ts.register_type(n->participant_);
  }
  // The participant's defaults (what PUBLISHER_QOS_DEFAULT stands for, XML included), plus the partition.
  dds::PublisherQos pubq = n->participant_->get_default_publisher_qos();
  dds::SubscriberQos subq = n->participant_->get_default_subscriber_qos();
  apply_system_partition(d.system_id(), pubq, subq);
  {
    const StopSignalsBlocked no_signals_in_dds_threads;
    n->pub_ = n->participant_->create_publisher(pubq);
    n->sub_ = n->participant_->create_subscriber(subq);
  }
  if (!n->pub_ || !n->sub_) return Status(StatusCode::Unavailable, "cannot create publisher/subscriber");
  if (!d.system_id().empty()) spdlog::info("system '{}' (DDS partition)", d.system_id());
  spdlog::debug("DDS participant '{}' on domain {} ({})", name, n->domain_,
                n->xml_ ? cfg.profiles_file : std::string("built-in QoS"));
  return n;
}

DdsNode::~DdsNode() {
  if (participant_) {
    // First give every writer a bounded chance to deliver what it holds (3 s in all), then empty
    // its history. Deleting a reliable writer that still holds thousands of unacknowledged samples
    // releases them one by one under a lock that the heartbeat event keeps taking (it scans the
    // history for gaps on every 20 ms heartbeat): with a matched reader far behind, measured >85 s
    // (not finished) to exit after 160,000 samples at --rate 0; clearing takes milliseconds.
    // Waiting first matters: that slow deletion used to give late readers time to repair their
    // last samples, and a process that exits right after its last write (fusion --exit-at-end)
    // must still deliver them.
    // A BEST_EFFORT writer gets no acknowledgement, so it cannot know when its readers have its
    // last samples. Measured: the gateway's end-of-stream marker (its last sample) was lost in 2
    // of 5 runs on a loaded machine when the writer was deleted at once, in none since this grace
    // period. Likely cause, not proven: the deletion, announced on the discovery channel,
    // overtakes the last samples on the data channel, and a best-effort reader drops samples of a
    // writer it no longer has matched (over shared memory, releasing the samples would lose them
    // too).
    bool best_effort = false;
    for (auto* w : writers_) best_effort = best_effort || w->get_qos().reliability().kind == dds::BEST_EFFORT_RELIABILITY_QOS;
    if (best_effort) std::this_thread::sleep_for(kBestEffortGrace);
    const Deadline deadline(std::chrono::seconds(3));
    for (auto* w : writers_) {
      const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(deadline.left());
      if (left.count() > 0)
        w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(static_cast<int32_t>(left.count() / 1000000000),
                                                                   static_cast<uint32_t>(left.count() % 1000000000)));
      std::size_t removed = 0;
      w->clear_history(&removed);
      if (removed) spdlog::debug("DDS: cleared {} samples from the {} history at exit", removed, w->get_topic()->get_name());
    }
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  dds::Log::Flush();
}

dds::Topic* DdsNode::topic(TopicId t) {
  auto& slot = topics_[static_cast<int>(t)];
  if (!slot) slot = participant_->create_topic(info(t).name, info(t).type, dds::TOPIC_QOS_DEFAULT);
  return slot;
}

dds::DataWriter* DdsNode::writer(TopicId t, int flow_window_per_instance) {
  dds::DataWriterQos q = pub_->get_default_datawriter_qos();
  if (!xml_ || pub_->get_datawriter_qos_from_profile(info(t).wprof, q) != ReturnCode_t::RETCODE_OK) {
    if (xml_) spdlog::warn("no XML profile '{}': using built-in QoS", info(t).wprof);
    q.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
    builtin_history(t, q.history(), q.durability(), q.resource_limits());
    q.reliable_writer_qos().times.heartbeatPeriod = {0, 20'000'000};  // 20 ms: fast repair
    q.publish_mode().kind = dds::SYNCHRONOUS_PUBLISH_MODE;
    q.reliability().max_blocking_time = {1, 0};
  }
  if ((t == TopicId::Imu || t == TopicId::ImuFrame) && imu_best_effort_) {
    q.reliability().kind = dds::BEST_EFFORT_RELIABILITY_QOS;
    spdlog::info("{} writer: BEST_EFFORT (dds.imu_best_effort)", info(t).name);
  }
  // A frame carries one tick of every sensor, so the same depth bounds frames per writer.
  if ((t == TopicId::Imu || t == TopicId::ImuFrame) && live_imu_depth_ > 0 && flow_window_per_instance <= 0) {
    bound_history(live_imu_depth_, q.history(), q.resource_limits());
    spdlog::debug("{} writer: KEEP_LAST {} per instance (live)", info(t).name, live_imu_depth_);
  }
  if (flow_window_per_instance > 0 && q.reliability().kind == dds::RELIABLE_RELIABILITY_QOS &&
      q.history().kind == dds::KEEP_LAST_HISTORY_QOS && q.history().depth > 1) {
    q.resource_limits().max_samples_per_instance = std::min(q.history().depth, flow_window_per_instance);
    q.history().kind = dds::KEEP_ALL_HISTORY_QOS;
    // write() blocks this long at most, then fails; the caller retries while readers are matched.
    q.reliability().max_blocking_time = {1, 0};
    spdlog::debug("{} writer: KEEP_ALL, at most {} unacknowledged per instance", info(t).name,
                  q.resource_limits().max_samples_per_instance);
  }
  // Live streams: fewer heartbeats (and so fewer ACKNACKs), see config.proto live_heartbeat_ms.
  const bool stream = t == TopicId::Imu || t == TopicId::ImuFrame || t == TopicId::Angle || t == TopicId::AngleFrame;
  if (stream && live_heartbeat_ms_ > 0 && flow_window_per_instance <= 0 &&
      q.reliability().kind == dds::RELIABLE_RELIABILITY_QOS) {
    q.reliable_writer_qos().times.heartbeatPeriod = {live_heartbeat_ms_ / 1000,
                                                     static_cast<std::uint32_t>(live_heartbeat_ms_ % 1000) * 1'000'000u};
    // NACK suppression: Fast DDS marks a sample sent to a reader "underway" and arms a timer
    // that turns it into "unacknowledged" (repairable) after nackSupressionDuration. At the
    // default 0 the timer fires at once, so every write woke the event thread once per matched
    // reader (perf: ReaderProxy::perform_nack_supression, 340 wake-ups/s in the gateway and in
    // the fusion at 8 sensors, K = 10). The timer is not pushed back by later writes, so with half
    // a heartbeat it fires at most twice per heartbeat; a NACK that comes within that time of a
    // sample's first sending is answered at the next heartbeat's NACK instead.
    const int nack_ms = live_heartbeat_ms_ / 2;
    q.reliable_writer_qos().times.nackSupressionDuration = {nack_ms / 1000,
                                                            static_cast<std::uint32_t>(nack_ms % 1000) * 1'000'000u};
    spdlog::debug("{} writer: heartbeat every {} ms, NACK suppression {} ms (live)", info(t).name,
                  live_heartbeat_ms_, nack_ms);
  }
  apply_fitter_failover(failover_, t, q);
  set_data_sharing(data_sharing_, q.data_sharing());
  dds::DataWriter* w = nullptr;
  {
    const StopSignalsBlocked no_signals_in_dds_threads;
    w = pub_->create_datawriter(topic(t), q);
  }
  if (!w) spdlog::error("cannot create writer on {}", info(t).name);
  else writers_.push_back(w);
  return w;
}

dds::DataReader* DdsNode::reader(TopicId t, bool live_bounded) {
  dds::DataReaderQos q = sub_->get_default_datareader_qos();
  if (!xml_ || sub_->get_datareader_qos_from_profile(info(t).rprof, q) != ReturnCode_t::RETCODE_OK) {
    if (xml_) spdlog::warn("no XML profile '{}': using built-in QoS", info(t).rprof);
    q.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;  // reader default is BEST_EFFORT
    builtin_history(t, q.history(), q.durability(), q.resource_limits());
  }
  if ((t == TopicId::Imu || t == TopicId::ImuFrame) && imu_best_effort_) {
    q.reliability().kind = dds::BEST_EFFORT_RELIABILITY_QOS;
    spdlog::info("{} reader: BEST_EFFORT (dds.imu_best_effort)", info(t).name);
  }
  if ((t == TopicId::Imu || t == TopicId::ImuFrame) && live_bounded && live_imu_depth_ > 0) {
    bound_history(live_imu_depth_, q.history(), q.resource_limits());
    spdlog::debug("{} reader: KEEP_LAST {} per instance (live)", info(t).name, live_imu_depth_);
  }
  apply_fitter_failover(failover_, t, q);
  set_data_sharing(data_sharing_, q.data_sharing());
  dds::DataReader* r = nullptr;
  {
    const StopSignalsBlocked no_signals_in_dds_threads;
    r = sub_->create_datareader(topic(t), q);
  }
  if (!r) spdlog::error("cannot create reader on {}", info(t).name);
  return r;
}

int flow_window_per_instance(int instances) {
  constexpr int kInFlight = 384;  // below the 512-message SHM port, with room for other traffic
  return std::clamp(kInFlight / std::max(instances, 1), 8, 128);
}

int matched_readers(dds::DataWriter* w) {
  dds::PublicationMatchedStatus st;
  w->get_publication_matched_status(st);
  return st.current_count;
}
int matched_writers(dds::DataReader* r) {
  dds::SubscriptionMatchedStatus st;
  r->get_subscription_matched_status(st);
  return st.current_count;
}

// Matching is announced by no condition the callers wait on: look every 5 ms.
constexpr int kMatchPollMs = 5;

bool wait_for_readers(dds::DataWriter* w, int n, int timeout_ms) {
  if (wait_until(Deadline::in_ms(timeout_ms), [&] { return matched_readers(w) >= n; }, sleep_step(kMatchPollMs)) !=
      WaitResult::Met)
    return false;
  // Matching is not symmetric: the writer may see a reader before that reader has matched the
  // writer, and a BEST_EFFORT reader drops what comes before (measured: the gateway's first sample
  // was lost in 1 of 7 runs on a loaded machine). A RELIABLE writer repairs that; a best-effort
  // one cannot know, so it waits a little longer.
  if (w->get_qos().reliability().kind == dds::BEST_EFFORT_RELIABILITY_QOS)
    std::this_thread::sleep_for(kBestEffortMatchSettle);
  return true;
}

bool write_flow_controlled(dds::DataWriter* w, void* sample, double* waited_s, int max_wait_ms, bool* timed_out) {
  if (timed_out) *timed_out = false;
  if (w->write(sample)) return true;
  // Only a KEEP_ALL writer (flow-controlled, see DdsNode::writer) fails because a reader is
  // behind; anything else is a real failure.
  if (w->get_qos().history().kind != dds::KEEP_ALL_HISTORY_QOS) return false;
  const auto t0 = std::chrono::steady_clock::now();
  bool ok = false, warned = false;
  const auto limit = std::chrono::milliseconds(max_wait_ms);
  while (!ok && !shutdown_requested() && matched_readers(w) > 0) {
    if (max_wait_ms > 0 && std::chrono::steady_clock::now() - t0 >= limit) {
      if (timed_out) *timed_out = true;
      break;
    }
    if (!warned)
      spdlog::warn("{}: a reader is a whole window behind; waiting for it", w->get_topic()->get_name());
    warned = true;
    ok = w->write(sample);  // blocks up to max_blocking_time (1 s)
  }
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (warned) spdlog::info("{}: resumed after {:.1f} s", w->get_topic()->get_name(), waited);
  if (waited_s) *waited_s += waited;
  return ok;
}
bool wait_for_writers(dds::DataReader* r, int n, int timeout_ms) {
  return wait_until(Deadline::in_ms(timeout_ms), [&] { return matched_writers(r) >= n; }, sleep_step(kMatchPollMs)) ==
         WaitResult::Met;
}

}  // namespace jointflow::svc
