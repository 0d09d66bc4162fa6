#include "command_handler.hpp"

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "jointflow/zero_command.hpp"

namespace jointflow::svc {

namespace {

// A field from outside, made printable and bounded for logs and the answer's key.
std::string bounded(const std::string& s, std::size_t n) {
  std::string out;
  for (char c : s.substr(0, n)) out += (c >= 0x20 && c < 0x7f) ? c : '?';
  return out;
}

}  // namespace

CommandHandler::CommandHandler(DdsNode& node, std::vector<std::string> joint_ids) : joints_(std::move(joint_ids)) {
  reader_ = node.reader(TopicId::Command);
  writer_ = node.writer(TopicId::CommandResult);
}

void CommandHandler::poll(const std::vector<AngleFusion*>& fusions, const std::vector<std::uint64_t>& next_output) {
  msg::ZeroCommand c;
  dds::SampleInfo info;
  while (reader_->take_next_sample(&c, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    // A sender resends until it has an answer (svc::ZeroClient): each id is taken once.
    if (std::find(seen_.begin(), seen_.end(), c.command_id()) != seen_.end()) continue;
    seen_.push_back(c.command_id());
    if (seen_.size() > 1024) seen_.pop_front();
    ++received_;
    const std::string joint = bounded(c.joint_id(), kMaxCommandJointId);
    const std::string sender = bounded(c.sender(), 64);
    std::size_t k = 0;
    while (k < joints_.size() && joints_[k] != c.joint_id()) ++k;
    if (k == joints_.size()) {
      reply(c, joint, false, -1, 0, 0,
            c.joint_id().size() > kMaxCommandJointId ? "unknown joint (id longer than 64 characters)"
                                                     : "unknown joint '" + joint + "'");
      spdlog::warn("[command] rejected from '{}': unknown joint '{}'", sender, joint);
      continue;
    }
    ZeroRequest r{c.command_id(), c.apply_index(), c.angle_deg(), c.last_s()};
    Result<ZeroCommand> placed = place_zero_request(r, next_output[k]);
    Status queued = placed ? fusions[k]->request_zero(*placed) : placed.status();
    if (!queued) {
      reply(c, joint, false, placed ? std::int64_t(placed->apply_index) : -1, 0, 0, queued.message());
      spdlog::warn("[command] joint={} rejected from '{}': {}", joint, sender, queued.message());
      continue;
    }
    spdlog::info("[command] joint={} zero to {} deg over the last {} s, from '{}', at sample {}", joint, c.angle_deg(),
                 c.last_s(), sender, placed->apply_index);
  }
}

void CommandHandler::answer(std::size_t k, AngleFusion& fusion) {
  for (const ZeroCommandOutcome& o : fusion.take_command_outcomes()) {
    msg::ZeroCommand c;
    c.command_id(o.id);
    c.angle_deg(o.angle_deg);
    c.last_s(o.last_s);
    reply(c, joints_[k], o.applied, std::int64_t(o.apply_index), o.t0, o.t1, o.reason);
    if (o.applied)
      spdlog::info("[command] joint={} zero applied at sample {} (t={:.3f} s): {} deg over {:.3f}..{:.3f} s", joints_[k],
                   o.apply_index, o.t1, o.angle_deg, o.t0, o.t1);
    else
      spdlog::warn("[command] joint={} rejected at sample {}: {}", joints_[k], o.apply_index, o.reason);
  }
}

void CommandHandler::reply(const msg::ZeroCommand& c, const std::string& joint, bool applied, std::int64_t index,
                           double t0, double t1, const std::string& reason) {
  if (applied) ++applied_;
  else ++rejected_;
  result_.joint_id(joint);
  result_.command_id(c.command_id());
  result_.applied(applied);
  result_.apply_index(index);
  result_.time_s(applied ? t1 : 0.0);
  result_.t0(applied ? t0 : 0.0);
  result_.angle_deg(c.angle_deg());
  result_.last_s(c.last_s());
  result_.rejected_total(rejected_);
  result_.reason(reason);
  if (!writer_->write(&result_)) spdlog::warn("[command] answer to {} not written", joint);
}

void CommandHandler::log_totals() const {
  spdlog::log(rejected_ ? spdlog::level::warn : spdlog::level::info, "[commands] received={} applied={} rejected={}",
              received_, applied_, rejected_);
}

}  // namespace jointflow::svc
