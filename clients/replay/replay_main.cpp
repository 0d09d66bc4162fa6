// jointflow-replay: publish the samples of jointflow recordings (MCAP files written by
// jointflow-record) on DDS again, in real time, at x rate or as fast as possible; with loop,
// start offset, duration and topic filter; and a lockstep mode that, like the gateway's, never
// runs more than lockstep.max_in_flight samples ahead of the fitter and fusion services. Every
// writer is flow-controlled (DdsNode::writer with a window): a slow reliable reader pauses the
// replay instead of losing samples (docs/RECORDING.md).
// Payloads are published exactly as recorded (publish_ns included, unless --restamp), so
// record -> replay -> record gives bit-identical samples.
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <map>
#include <regex>
#include <set>
#include <thread>

#include "dds_proto.hpp"
#include "jointflow/exit_codes.hpp"
#include "jointflow/mcap/reader.hpp"
#include "jointflow/svc/config.hpp"
#include "jointflow/svc/consumer_gate.hpp"
#include "jointflow/svc/dds.hpp"
#include "jointflow/svc/deadline.hpp"
#include "jointflow/svc/process.hpp"
#include "jointflow/svc/replay_pacer.hpp"

using namespace jointflow;

namespace {

struct Options {
  svc::CommonOptions common;
  std::vector<std::string> files;
  double rate = 1.0;  // 0 = as fast as possible
  bool fast = false;
  bool loop = false;
  double start_s = 0, duration_s = 0;
  std::vector<std::string> topics;
  std::string topic_regex;
  bool lockstep = false;
  int wait_readers = 0;
  double wait_timeout_s = 30;
  bool restamp = false;
};

struct Sample {
  svc::TopicId topic;
  std::uint64_t log_time;
  mcap::Bytes payload;
};

const svc::TopicId kAll[] = {svc::TopicId::Imu,      svc::TopicId::Params,  svc::TopicId::Boundary,
                             svc::TopicId::Angle,    svc::TopicId::Progress, svc::TopicId::Command,
                             svc::TopicId::CommandResult};

bool topic_id(const std::string& name, svc::TopicId& out) {
  for (auto id : kAll)
    if (name == svc::topic_name(id)) {
      out = id;
      return true;
    }
  return false;
}

Result<std::vector<Sample>> load(const Options& o) {
  std::regex re;
  if (!o.topic_regex.empty()) re = std::regex(o.topic_regex);
  std::vector<Sample> out;
  for (const auto& f : o.files) {
    std::map<std::uint16_t, std::pair<bool, svc::TopicId>> chan;  // replayed?, topic
    mcap::ReadVisitor v;
    v.on_channel = [&](const mcap::Channel& c) {
      svc::TopicId id{};
      bool on = topic_id(c.topic, id);
      if (on && !o.topics.empty()) on = std::find(o.topics.begin(), o.topics.end(), c.topic) != o.topics.end();
      else if (on) on = id != svc::TopicId::Progress;  // flow control of another run: only on request
      if (on && !o.topic_regex.empty()) on = std::regex_match(c.topic, re);
      chan[c.id] = {on, id};
    };
    v.on_message = [&](const mcap::Message& m) {
      const auto& [on, id] = chan[m.channel_id];
      if (on) out.push_back({id, m.log_time, m.data});
    };
    auto r = mcap::read_file(f, v);  // strict except for a truncated tail
    if (!r) return r.status();
    if (r->truncated) spdlog::warn("{}: truncated, replaying every whole chunk", f);
  }
  std::stable_sort(out.begin(), out.end(), [](const Sample& a, const Sample& b) { return a.log_time < b.log_time; });
  if (out.empty()) return out;
  const std::uint64_t t0 = out.front().log_time + std::uint64_t(o.start_s * 1e9);
  const std::uint64_t t1 = o.duration_s > 0 ? t0 + std::uint64_t(o.duration_s * 1e9) : UINT64_MAX;
  out.erase(std::remove_if(out.begin(), out.end(), [&](const Sample& s) { return s.log_time < t0 || s.log_time >= t1; }),
            out.end());
  return out;
}

// The DDS key of a recorded sample (sensor or joint id); "" if it does not decode (publish reports it).
std::string key_of(const Sample& s) {
  const int n = int(s.payload.size());
  switch (s.topic) {
    case svc::TopicId::Imu: {
      recording::ImuSample p;
      return p.ParseFromArray(s.payload.data(), n) ? p.sensor_id() : std::string();
    }
    case svc::TopicId::Params:
    case svc::TopicId::Boundary: {
      recording::JointParameters p;
      return p.ParseFromArray(s.payload.data(), n) ? p.joint_id() : std::string();
    }
    case svc::TopicId::Angle: {
      recording::JointAngle p;
      return p.ParseFromArray(s.payload.data(), n) ? p.joint_id() : std::string();
    }
    case svc::TopicId::Progress: {
      recording::Progress p;
      return p.ParseFromArray(s.payload.data(), n) ? p.consumer() + "/" + p.joint_id() : std::string();
    }
    case svc::TopicId::ImuFrame:    // recordings hold readings (jointflow/imu), never frames,
    case svc::TopicId::AngleFrame: break;  // and angles (jointflow/angle), never angle frames
    case svc::TopicId::Command: {
      recording::ZeroCommand p;
      return p.ParseFromArray(s.payload.data(), n) ? p.joint_id() : std::string();
    }
    case svc::TopicId::CommandResult: {
      recording::CommandResult p;
      return p.ParseFromArray(s.payload.data(), n) ? p.joint_id() : std::string();
    }
  }
  return {};
}

// Decodes a recorded payload and writes it on its topic.
class Publisher {
 public:
  Publisher(svc::DdsNode& node, bool restamp) : restamp_(restamp) {
    for (auto id : kAll) writers_[int(id)] = nullptr;
    (void)node;
  }
  // Flow-controlled (never overwrites what a reader has not acknowledged), see DdsNode::writer.
  bool open(svc::DdsNode& node, svc::TopicId id, int window_per_instance) {
    if (!writers_[int(id)]) writers_[int(id)] = node.writer(id, window_per_instance);
    return writers_[int(id)] != nullptr;
  }
  svc::dds::DataWriter* writer(svc::TopicId id) { return writers_[int(id)]; }
  // Decodes and writes one sample, waiting for a reader that is a whole window behind
  // (svc::write_flow_controlled); false when it does not decode or is not written.
  bool publish(const Sample& s) {
    svc::dds::DataWriter* w = writers_[int(s.topic)];
    const int n = int(s.payload.size());
    const auto write = [&](void* m) { return svc::write_flow_controlled(w, m, &paused_s_, stall_ms_, &stalled_); };
    switch (s.topic) {
      case svc::TopicId::Imu: {
        recording::ImuSample p;
        if (!p.ParseFromArray(s.payload.data(), n)) return false;
        record::from_proto(p, imu_);
        if (restamp_) imu_.publish_ns(svc::monotonic_ns());
        return write(&imu_);
      }
      case svc::TopicId::Params:
      case svc::TopicId::Boundary: {
        recording::JointParameters p;
        if (!p.ParseFromArray(s.payload.data(), n)) return false;
        record::from_proto(p, params_);
        return write(&params_);
      }
      case svc::TopicId::Angle: {
        recording::JointAngle p;
        if (!p.ParseFromArray(s.payload.data(), n)) return false;
        record::from_proto(p, angle_);
        if (restamp_) angle_.publish_ns(svc::monotonic_ns());
        return write(&angle_);
      }
      case svc::TopicId::Progress: {
        recording::Progress p;
        if (!p.ParseFromArray(s.payload.data(), n)) return false;
        record::from_proto(p, progress_);
        return write(&progress_);
      }
      case svc::TopicId::ImuFrame:
      case svc::TopicId::AngleFrame: break;  // never loaded (see key_of)
      case svc::TopicId::Command: {
        recording::ZeroCommand p;
        if (!p.ParseFromArray(s.payload.data(), n)) return false;
        record::from_proto(p, command_);
        return write(&command_);
      }
      case svc::TopicId::CommandResult: {
        recording::CommandResult p;
        if (!p.ParseFromArray(s.payload.data(), n)) return false;
        record::from_proto(p, result_);
        return write(&result_);
      }
    }
    return false;
  }
  // Seconds spent waiting for slow readers so far.
  double paused_s() const { return paused_s_; }
  // Lockstep: a reader a whole window behind for this long is a stall (0 = wait while it is matched).
  void set_stall_ms(int ms) { stall_ms_ = ms; }
  bool stalled() const { return stalled_; }  // the last publish() ended by that bound

 private:
  bool restamp_;
  svc::dds::DataWriter* writers_[svc::kTopicCount] = {};
  msg::ZeroCommand command_;
  msg::CommandResult result_;
  msg::ImuSample imu_;
  msg::JointParameters params_;
  msg::JointAngle angle_;
  msg::Progress progress_;
  double paused_s_ = 0;
  int stall_ms_ = 0;
  bool stalled_ = false;
};

// The applied commands of a recording (jointflow/command_result), as commands tagged with the
// sample index they applied at; removes both command topics from `samples`. A result that does not
// decode is skipped with a warning (a hostile file must not stop the replay of the rest).
std::vector<msg::ZeroCommand> tagged_commands(std::vector<Sample>& samples) {
  std::vector<msg::ZeroCommand> out;
  std::uint64_t bad = 0;
  for (const Sample& s : samples) {
    if (s.topic != svc::TopicId::CommandResult) continue;
    recording::CommandResult r;
    if (!r.ParseFromArray(s.payload.data(), int(s.payload.size()))) {
      ++bad;
      continue;
    }
    if (!r.applied() || r.apply_index() < 0) continue;
    msg::ZeroCommand c;
    c.joint_id(r.joint_id());
    c.command_id(r.command_id());
    c.apply_index(r.apply_index());
    c.angle_deg(r.angle_deg());
    c.last_s(r.last_s());
    c.sender("jointflow-replay");
    out.push_back(c);
  }
  if (bad) spdlog::warn("jointflow/command_result: {} recorded result(s) do not decode; skipped", bad);
  samples.erase(std::remove_if(samples.begin(), samples.end(),
                               [](const Sample& s) {
                                 return s.topic == svc::TopicId::Command || s.topic == svc::TopicId::CommandResult;
                               }),
                samples.end());
  return out;
}

// Lockstep: the tagged commands reach the fusion before any IMU sample (the fusion reads its
// commands before it processes a pair), so each applies at exactly its sample: acknowledged by
// every matched reader before the replay goes on.
bool publish_tagged_commands(svc::DdsNode& node, const svc::LoadedConfig& cfg, std::vector<msg::ZeroCommand>& cmds) {
  svc::dds::DataWriter* w = node.writer(svc::TopicId::Command);
  if (!w) return false;
  if (!svc::wait_for_readers(w, 1, cfg.consumers_wait_ms())) {
    spdlog::error("jointflow/command: no fusion within {} ms for the {} recorded re-zero(s)", cfg.consumers_wait_ms(),
                  cmds.size());
    return false;
  }
  for (auto& c : cmds) {
    if (!w->write(&c)) {
      spdlog::error("jointflow/command: write failed");
      return false;
    }
    spdlog::info("jointflow/command: joint {} re-zero to {} deg at sample {}", c.joint_id(), c.angle_deg(),
                 c.apply_index());
  }
  if (w->wait_for_acknowledgments({10, 0}) != ReturnCode_t::RETCODE_OK) {
    spdlog::error("jointflow/command: the fusion did not acknowledge the recorded re-zeros within 10 s");
    return false;
  }
  return true;
}

int replay(const Options& o) {
  auto cfg = svc::load_config(o.common.config);
  if (!cfg) {
    spdlog::error("{}", cfg.status().message());
    return 2;
  }
  for (const auto& t : o.topics) {
    svc::TopicId id{};
    if (!topic_id(t, id)) {
      spdlog::error("--topic: unknown topic '{}'", t);
      return 2;
    }
  }
  Result<std::vector<Sample>> samples = Status::invalid("");
  try {
    samples = load(o);
  } catch (const std::regex_error& e) {
    spdlog::error("--topic-regex: {}", e.what());
    return 2;
  }
  if (!samples) {
    spdlog::error("{}", samples.status().message());
    return 1;
  }
  if (samples->empty()) {
    spdlog::error("nothing to replay (check --topic, --start, --duration)");
    return 1;
  }
  // Lockstep: the recorded commands were answered already; what made the output is each applied
  // one at its sample. Those go out again as commands tagged with that sample, before any IMU
  // sample (publish_tagged_commands), and neither topic is replayed as recorded.
  std::vector<msg::ZeroCommand> tagged;
  if (o.lockstep) {
    tagged = tagged_commands(samples.value());
    if (!tagged.empty() && o.start_s > 0)
      spdlog::warn("--start with recorded re-zero commands: their sample indices count from the recording's start");
  }
  if (samples->empty()) {
    spdlog::error("nothing to replay but re-zero commands (add --topic jointflow/imu)");
    return 1;
  }
  auto node = svc::DdsNode::create(*cfg, o.common.domain, "jointflow-replay");
  if (!node) {
    spdlog::error("{}", node.status().message());
    return 1;
  }
  Publisher pub(**node, o.restamp);
  std::map<svc::TopicId, std::uint64_t> counts;
  std::set<std::pair<svc::TopicId, std::string>> keys;
  for (const auto& s : *samples) {
    ++counts[s.topic];
    keys.emplace(s.topic, key_of(s));
  }
  const int window = svc::flow_window_per_instance(int(keys.size()));
  spdlog::debug("{} keys: at most {} unacknowledged samples per key", keys.size(), window);
  for (const auto& [id, n] : counts) {
    if (!pub.open(**node, id, window)) return 1;
    if (o.wait_readers > 0 &&
        !svc::wait_for_readers(pub.writer(id), o.wait_readers, int(o.wait_timeout_s * 1000))) {
      spdlog::error("{}: fewer than {} reader(s) within {} s", svc::topic_name(id), o.wait_readers, o.wait_timeout_s);
      return 4;
    }
    spdlog::info("{}: {} samples to replay", svc::topic_name(id), n);
  }

  std::unique_ptr<svc::ConsumerGate> gate;
  if (o.lockstep) {
    auto* r = (*node)->reader(svc::TopicId::Progress);
    if (!r) return 1;
    gate = std::make_unique<svc::ConsumerGate>(r, *cfg);
    pub.set_stall_ms(static_cast<int>(cfg->progress_stall_ms()));
    spdlog::info("lockstep: waiting for fitter and fusion");
    // Their progress says they run, not that their IMU readers have matched this writer: a
    // VOLATILE reader the writer has not matched yet misses the first samples for good (seen: a
    // replay's first 88 samples lost, integration.rezero_lockstep). Once the writer has matched
    // them, RELIABLE delivery covers the rest (as the gateway's lockstep start does).
    svc::dds::DataWriter* imu = pub.writer(svc::TopicId::Imu);
    const auto imu_matched = [&] { return imu == nullptr || svc::matched_readers(imu) >= 2; };
    if (svc::wait_until(svc::Deadline::in_ms(cfg->consumers_wait_ms()), [&] { return gate->all_seen() && imu_matched(); },
                        [&] { gate->wait(50); }) == svc::WaitResult::TimedOut) {
      spdlog::error("lockstep: fitter/fusion did not report within {} ms (missing: {}; imu readers matched: {} of 2)",
                    cfg->consumers_wait_ms(), gate->missing().empty() ? "none" : gate->missing(),
                    imu ? svc::matched_readers(imu) : 0);
      return 4;
    }
  }
  if (!tagged.empty() && !publish_tagged_commands(**node, *cfg, tagged)) return 4;
  svc::ReplayPacer pacer(o.fast ? 0.0 : o.rate);
  const std::uint64_t in_flight = cfg->max_in_flight();
  std::uint64_t published = 0, failed = 0;
  int pass = 0;
  do {
    const auto start = std::chrono::steady_clock::now();
    pacer.start();
    const std::uint64_t t0 = samples->front().log_time;
    for (const auto& s : *samples) {
      if (svc::shutdown_requested()) break;
      if (!pacer.wait_for(double(s.log_time - t0) * 1e-9)) break;
      if (gate && s.topic == svc::TopicId::Imu) {
        recording::ImuSample peek;
        peek.ParseFromArray(s.payload.data(), int(s.payload.size()));
        gate->poll();
        // As the gateway's lockstep: stalled = no progress for progress_stall_ms (each progress
        // starts a new wait). It used to wait forever for a hung fitter or fusion.
        while (!(peek.flags() & msg::IMU_END_OF_STREAM) && peek.seq() >= gate->min_processed() + in_flight) {
          const std::uint64_t seen = gate->min_processed();
          const svc::WaitResult progress = svc::wait_until(svc::Deadline::in_ms(cfg->progress_stall_ms()),
                                                           [&] { return gate->min_processed() != seen; },
                                                           [&] { gate->wait(20); });
          if (progress == svc::WaitResult::Stopped) break;
          if (progress == svc::WaitResult::TimedOut) {
            spdlog::error("lockstep: consumers made no progress for {} ms at IMU seq {} (slowest at {}, {} published)",
                          cfg->progress_stall_ms(), peek.seq(), gate->min_processed(), published);
            return exit_code::kStalled;  // as the gateway
          }
        }
      }
      if (pub.publish(s)) {
        ++published;
      } else if (pub.stalled()) {
        spdlog::error("lockstep: a reader acknowledged nothing for {} ms at {} sample {} ({} published)",
                      cfg->progress_stall_ms(), svc::topic_name(s.topic), published + failed, published);
        return exit_code::kStalled;
      } else {
        ++failed;
      }
    }
    ++pass;
    spdlog::info("pass {}: {} published, {} failed in {:.1f} s, {:.1f} s paused for slow readers", pass, published,
                 failed, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), pub.paused_s());
  } while (o.loop && !svc::shutdown_requested());
  // Done only when every matched reader has everything (or has gone, or on SIGINT).
  for (const auto& [id, n] : counts) {
    auto* w = pub.writer(id);
    const auto t_wait = std::chrono::steady_clock::now();
    bool warned = false;
    while (w->wait_for_acknowledgments({1, 0}) != ReturnCode_t::RETCODE_OK && !svc::shutdown_requested() &&
           svc::matched_readers(w) > 0) {
      if (!warned && std::chrono::steady_clock::now() - t_wait > std::chrono::seconds(5)) {
        spdlog::warn("{}: waiting for a reader to acknowledge the last samples", svc::topic_name(id));
        warned = true;
      }
    }
  }
  return failed ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"jointflow-replay: publish recorded jointflow samples (MCAP files from jointflow-record) on DDS.\n"
               "Flow-controlled: it pauses for a reliable reader that falls behind instead of making it lose samples."};
  svc::add_common_options(app, o.common, true);
  app.add_option("files", o.files, "recording(s), played in order (split parts: give them all)")->required()
      ->check(CLI::ExistingFile);
  app.add_option("--rate", o.rate, "speed factor: 1 = real time, 2 = twice as fast")
      ->check(CLI::PositiveNumber)->capture_default_str();
  app.add_flag("--fast", o.fast, "as fast as possible");
  app.add_flag("--loop", o.loop, "start over at the end, until SIGINT");
  app.add_option("--start", o.start_s, "skip this many seconds from the start")->check(CLI::NonNegativeNumber);
  app.add_option("--duration", o.duration_s, "replay only this many seconds (0 = all)")->check(CLI::NonNegativeNumber);
  app.add_option("--topic", o.topics, "replay only this topic (repeatable); default: every recorded jointflow topic "
                                      "except jointflow/progress");
  app.add_option("--topic-regex", o.topic_regex, "replay only topics whose whole name matches");
  app.add_flag("--lockstep", o.lockstep, "never more than lockstep.max_in_flight IMU samples ahead of fitter+fusion; "
                                         "recorded applied re-zeros (jointflow/command_result) go to the fusion first, "
                                         "tagged with their sample");
  app.add_option("--wait-readers", o.wait_readers, "wait for this many readers on every replayed topic first");
  app.add_option("--wait-timeout", o.wait_timeout_s, "seconds to wait for readers")->capture_default_str();
  app.add_flag("--restamp", o.restamp, "set publish_ns to the replay's clock (latency) instead of the recorded value");
  JF_PARSE_CLI(app, argc, argv);
  if (!svc::setup_logging("jointflow-replay", o.common.log_level)) {
    std::fprintf(stderr, "jointflow-replay: unknown --log-level '%s'\n", o.common.log_level.c_str());
    return 2;
  }
  svc::install_shutdown_handlers();
  return replay(o);
}
