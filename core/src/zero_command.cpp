#include "jointflow/zero_command.hpp"

namespace jointflow {

Result<ZeroCommand> place_zero_request(const ZeroRequest& r, std::uint64_t next_output) {
  ZeroCommand c;
  c.id = r.id;
  c.angle_deg = r.angle_deg;
  c.last_s = r.last_s;
  if (r.apply_index < -1) return Status::invalid("zero command apply_index must be -1 (next output) or a sample index");
  if (r.apply_index == -1) {
    c.apply_index = next_output;
  } else {
    c.apply_index = static_cast<std::uint64_t>(r.apply_index);
    if (c.apply_index < next_output)
      return Status::invalid("zero command for sample " + std::to_string(c.apply_index) + ": already output (next is " +
                             std::to_string(next_output) + ")");
  }
  if (const Status v = validate(c); !v) return v;
  return c;
}

}  // namespace jointflow
