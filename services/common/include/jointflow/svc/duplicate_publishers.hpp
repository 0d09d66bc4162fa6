#pragma once
// Detects a second publisher of the same key (sensor id on jointflow/imu, joint id on
// jointflow/params and jointflow/boundary) inside one system: two gateways with the same sensor
// id, or two fitters for the same joint, whose samples a reader receives interleaved. Their data
// then mixes silently (time going backwards, parameters switching fitters), so a consumer must say
// so. Header-only and DDS-free so that it is unit-tested alone; svc::PublisherWatch feeds it from
// DDS SampleInfo (the writer's GUID is the publication handle) and does the logging.
//
// A publisher is told apart by its 16-byte writer GUID (12-byte participant prefix + entity id).
// The rule is alternation: a key moving to a writer never seen on it is a takeover (a restarted
// gateway has a new GUID, and the old one never sends again); a key moving BACK to a writer that
// already sent it less than `active_window_ns` ago is a conflict: two writers are sending it at
// once. Two live gateways alternate within milliseconds, two fitters within a boundary or two, so
// the delay is one sample. (Whether the old writer is still matched would say it earlier, but
// Fast DDS 2.9.1's DataReader::get_matched_publications returns RETCODE_UNSUPPORTED, and a
// listener on unmatching raced the new writer's first samples in a test: unreliable.)
#include <array>
#include <cstdint>
#include <map>
#include <string>

namespace jointflow::svc {

class DuplicatePublishers {
 public:
  using WriterId = std::array<std::uint8_t, 16>;
  enum class Kind { First, Same, Takeover, Conflict };
  struct Observation {
    Kind kind;
    WriterId previous{};          // the key's writer before this sample (Takeover, Conflict)
    bool first_conflict = false;  // the first Conflict of this key: log it (once)
  };

  // Default window: 1 s. A writer of a live stream sends a key several times a second (IMU at
  // >= 10 Hz, parameters at every boundary, 4 Hz at 100 Hz).
  explicit DuplicatePublishers(std::int64_t active_window_ns = 1'000'000'000) : window_(active_window_ns) {}

  Observation observe(const std::string& key, const WriterId& writer, std::int64_t now_ns) {
    auto [it, fresh] = keys_.try_emplace(key);
    Key& k = it->second;
    Observation o{Kind::First};
    if (!fresh && k.current == writer) {
      o.kind = Kind::Same;
    } else if (!fresh) {
      o.previous = k.current;
      const auto seen = k.last_ns.find(writer);
      o.kind = seen != k.last_ns.end() && now_ns - seen->second < window_ ? Kind::Conflict : Kind::Takeover;
      if (o.kind == Kind::Conflict) {
        o.first_conflict = k.conflicts == 0;
        ++k.conflicts;
        ++total_conflicts_;
      }
    }
    k.current = writer;
    k.last_ns[writer] = now_ns;
    return o;
  }

  // Moves of `key` back to a writer that was still sending it (0 for a key never seen), and
  // over every key.
  std::uint64_t conflicts(const std::string& key) const {
    const auto it = keys_.find(key);
    return it == keys_.end() ? 0 : it->second.conflicts;
  }
  std::uint64_t total_conflicts() const { return total_conflicts_; }
  // Writers seen on `key` so far (0 for a key never seen).
  std::size_t writers(const std::string& key) const {
    const auto it = keys_.find(key);
    return it == keys_.end() ? 0 : it->second.last_ns.size();
  }

  struct Key {
    WriterId current{};
    std::map<WriterId, std::int64_t> last_ns;  // per writer seen on this key: its newest sample
    std::uint64_t conflicts = 0;
  };
  const std::map<std::string, Key>& keys() const { return keys_; }

 private:
  std::int64_t window_;
  std::map<std::string, Key> keys_;
  std::uint64_t total_conflicts_ = 0;
};

}  // namespace jointflow::svc
