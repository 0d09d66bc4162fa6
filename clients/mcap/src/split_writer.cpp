#include "jointflow/mcap/split_writer.hpp"

#include <cstdio>

namespace jointflow::mcap {

Result<std::unique_ptr<SplitWriter>> SplitWriter::create(const std::string& path, const WriterOptions& wopt,
                                                         const SplitOptions& sopt) {
  std::unique_ptr<SplitWriter> w(new SplitWriter(path, wopt, sopt));
  if (Status s = w->open_part(); !s) return s;
  return w;
}

SplitWriter::~SplitWriter() { (void)close(); }

std::string SplitWriter::part_path(std::size_t index) const {
  if (sopt_.max_bytes == 0 && sopt_.max_duration_ns == 0) return base_;
  const auto slash = base_.find_last_of('/');
  const auto dot = base_.find_last_of('.');
  const bool has_ext = dot != std::string::npos && (slash == std::string::npos || dot > slash);
  const std::string stem = has_ext ? base_.substr(0, dot) : base_;
  const std::string ext = has_ext ? base_.substr(dot) : ".mcap";
  char num[16];
  std::snprintf(num, sizeof num, "_%03zu", index);
  return stem + num + ext;
}

Status SplitWriter::open_part() {
  const std::string path = part_path(paths_.size());
  auto w = Writer::create(path, wopt_);
  if (!w) return w.status();
  current_ = std::move(w).value();
  for (const auto& s : schemas_)
    if (Status st = current_->add_schema(s); !st) return st;
  for (const auto& c : channels_)
    if (Status st = current_->add_channel(c); !st) return st;
  if (path != base_) {
    Status st = current_->add_metadata({"jointflow.part", {{"index", std::to_string(paths_.size())},
                                                           {"first_part", part_path(0)}}});
    if (!st) return st;
  }
  for (const auto& m : metadata_)
    if (Status st = current_->add_metadata(m); !st) return st;
  paths_.push_back(path);
  return Status::ok();
}

Status SplitWriter::rotate() {
  if (Status s = current_->close(); !s) return s;
  if (on_part_closed) on_part_closed(current_->path());
  return open_part();
}

Status SplitWriter::add_schema(const Schema& s) {
  if (Status st = current_->add_schema(s); !st) return st;
  for (const auto& k : schemas_)
    if (k.id == s.id) return Status::ok();
  schemas_.push_back(s);
  return Status::ok();
}

Status SplitWriter::add_channel(const Channel& c) {
  if (Status st = current_->add_channel(c); !st) return st;
  for (const auto& k : channels_)
    if (k.id == c.id) return Status::ok();
  channels_.push_back(c);
  return Status::ok();
}

Status SplitWriter::add_metadata(const Metadata& m) {
  if (Status st = current_->add_metadata(m); !st) return st;
  metadata_.push_back(m);
  return Status::ok();
}

Status SplitWriter::write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                          std::uint64_t publish_time, const std::uint8_t* data, std::size_t size) {
  if (closed_) return Status::invalid("split writer is closed");
  if (current_->message_count() > 0) {
    // ~40 bytes of record, index and summary overhead per message besides the payload.
    const bool too_big = sopt_.max_bytes != 0 && current_->size() + size + 40 > sopt_.max_bytes;
    const bool too_long = sopt_.max_duration_ns != 0 && log_time >= part_first_time_ &&
                          log_time - part_first_time_ >= sopt_.max_duration_ns;
    if (too_big || too_long) {
      if (Status s = rotate(); !s) return s;
    }
  }
  if (current_->message_count() == 0) part_first_time_ = log_time;
  if (Status s = current_->write(channel_id, sequence, log_time, publish_time, data, size); !s) return s;
  ++total_messages_;
  return Status::ok();
}

Status SplitWriter::close() {
  if (closed_) return Status::ok();
  closed_ = true;
  Status s = current_->close();
  if (s && on_part_closed) on_part_closed(current_->path());
  return s;
}

}  // namespace jointflow::mcap
