// Fuzz target: the interchange CSV reader (core/src/io). The reader takes a path, so each input is
// written to one memfd and read back through /proc/self/fd (the reader is not changed for the
// fuzzer). The first byte picks the options (units, repair, unit check); the rest is the file.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "jointflow/io/interchange_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const int fd = ::memfd_create("jf_fuzz_csv", 0);
  if (fd < 0) std::abort();
  static const std::string path = "/proc/self/fd/" + std::to_string(fd);
  if (size == 0) return 0;
  const std::uint8_t flags = data[0];
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, data + 1, size - 1, 0) != static_cast<ssize_t>(size - 1))
    std::abort();
  jointflow::io::CsvReadOptions opt;
  opt.gyro_unit = flags & 1 ? jointflow::io::GyroUnit::DegPerSec : jointflow::io::GyroUnit::RadPerSec;
  opt.acc_unit = flags & 2 ? jointflow::io::AccUnit::G : jointflow::io::AccUnit::MeterPerSec2;
  opt.repair = !(flags & 4);
  opt.check_units = !(flags & 8);
  auto r = jointflow::io::read_interchange_csv(path, opt);
  if (r) {
    // What a reader promises: one line number and one reference value per sample.
    if (r->lines.size() != r->samples.size() || r->ref_deg.size() != r->samples.size()) std::abort();
  }
  return 0;
}
