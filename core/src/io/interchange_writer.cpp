// write_interchange_csv: the canonical column order, shortest round-trip numbers (bit-exact on
// reading back), empty ref_deg for NaN. Built in one buffer and written with a single fwrite.
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "interchange_columns.hpp"
#include "jointflow/io/interchange_csv.hpp"

namespace jointflow::io {

namespace {

void append_vec(std::string& out, const Vec3& v) {
  for (int i = 0; i < 3; ++i) {
    out += ',';
    append_double_shortest(out, v[i]);
  }
}

}  // namespace

Status write_interchange_csv(const std::string& path, const std::vector<ImuPairSample>& samples,
                             const std::vector<double>& ref_deg) {
  const bool with_ref = !ref_deg.empty();
  if (with_ref && ref_deg.size() != samples.size())
    return Status::invalid(path + ": ref_deg has " + std::to_string(ref_deg.size()) +
                           " values for " + std::to_string(samples.size()) + " samples");
  std::string out;
  out.reserve(64 + samples.size() * 200);
  for (std::size_t c = 0; c < detail::kRequiredColumns; ++c) {
    if (c > 0) out += ',';
    out += detail::kColumnNames[c];
  }
  if (with_ref) {
    out += ',';
    out += detail::kRefColumn;
  }
  out += '\n';
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const ImuPairSample& s = samples[i];
    append_double_shortest(out, s.t);
    append_vec(out, s.gyr_t);
    append_vec(out, s.acc_t);
    append_vec(out, s.gyr_s);
    append_vec(out, s.acc_s);
    if (with_ref) {
      out += ',';
      if (!std::isnan(ref_deg[i])) append_double_shortest(out, ref_deg[i]);
    }
    out += '\n';
  }
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return Status::io(path + ": cannot create: " + std::strerror(errno));
  const std::size_t written = std::fwrite(out.data(), 1, out.size(), f);
  const bool failed = written != out.size() || std::ferror(f) != 0;
  if (std::fclose(f) != 0 || failed) return Status::io(path + ": write error");
  return Status::ok();
}

}  // namespace jointflow::io
