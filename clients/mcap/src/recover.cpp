#include "jointflow/mcap/recover.hpp"

#include <memory>

#include "jointflow/mcap/reader.hpp"

namespace jointflow::mcap {

Result<RecoverReport> recover(const std::string& in_path, const std::string& out_path,
                              std::uint64_t chunk_size) {
  if (in_path == out_path) return Status::invalid("recover: output must differ from input");
  WriterOptions wopt;
  wopt.chunk_size = chunk_size;
  wopt.chunk_max_age = std::chrono::nanoseconds(0);  // offline: chunks by size only
  std::unique_ptr<Writer> w;
  Status err;  // first error met inside a callback; later records are then ignored
  auto ensure_writer = [&](const Header& h) {
    if (w || !err) return;
    wopt.header = h;
    auto created = Writer::create(out_path, wopt);
    if (!created) {
      err = created.status();
      return;
    }
    w = std::move(created).value();
  };
  auto keep = [&](Status s) {
    if (err && !s) err = s;
  };

  ReadVisitor v;
  v.on_header = [&](const Header& h) { ensure_writer(h); };
  v.on_schema = [&](const Schema& s) { if (w && err) keep(w->add_schema(s)); };
  v.on_channel = [&](const Channel& c) { if (w && err) keep(w->add_channel(c)); };
  v.on_metadata = [&](const Metadata& m) { if (w && err) keep(w->add_metadata(m)); };
  v.on_message = [&](const Message& m) { if (w && err) keep(w->write(m)); };

  ReadOptions ropt;
  ropt.tolerate_damage = true;
  auto read = read_file(in_path, v, ropt);
  if (!read) return read.status();
  if (!err) return err;
  const ReadReport& r = *read;
  ensure_writer(r.header);  // an input cut inside its Header still yields a valid, empty file
  if (!err) return err;

  RecoverReport rep;
  rep.input_size = r.file_size;
  rep.kept_bytes = r.complete ? r.file_size : r.valid_data_end;
  rep.messages = r.messages;
  rep.input_was_complete = r.complete && r.damage.empty();
  if (!r.damage.empty()) rep.reason = r.damage;
  else if (r.truncated) rep.reason = "truncated";

  Metadata note{"jointflow.recovery",
                {{"source", in_path},
                 {"source_bytes", std::to_string(rep.input_size)},
                 {"kept_bytes", std::to_string(rep.kept_bytes)},
                 {"messages", std::to_string(rep.messages)},
                 {"reason", rep.reason.empty() ? "none (input was complete)" : rep.reason}}};
  if (Status s = w->add_metadata(note); !s) return s;
  if (Status s = w->close(); !s) return s;
  return rep;
}

}  // namespace jointflow::mcap
