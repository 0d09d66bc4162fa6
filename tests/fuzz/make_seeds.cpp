// Writes the generated part of the fuzz seed corpus: UDP datagrams (ImuPacket, as the boards and
// jointflow-imu-emulator send them) and small MCAP files (chunked and not, with schemas, channels,
// metadata, messages and a summary), each prefixed with the option byte its fuzz target expects.
// Usage: fuzz_make_seeds <udp_dir> <mcap_dir>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <tuple>

#include "imu_packet.pb.h"
#include "jointflow/mcap/writer.hpp"

namespace fs = std::filesystem;
using namespace jointflow;

namespace {

void put(const fs::path& p, const std::string& bytes) { std::ofstream(p, std::ios::binary) << bytes; }

std::string packet(const std::string& sensor, int readings, std::uint64_t seq0, bool eos, double time_s) {
  wire::ImuPacket p;
  p.set_protocol_version(1);
  p.set_sensor_id(sensor);
  for (int i = 0; i < readings; ++i) {
    auto* r = p.add_reading();
    r->set_seq(seq0 + static_cast<std::uint64_t>(i));
    r->set_timestamp_ns(1'000'000'000LL + 10'000'000LL * i);
    r->set_gx(0.1 * i);
    r->set_gy(-0.2);
    r->set_gz(1.5);
    r->set_ax(0.3);
    r->set_ay(9.81);
    r->set_az(-0.4);
    if (i == 1) r->set_gyro_missing(true);
    if (time_s != 0.0) r->set_time_s(time_s + 0.01 * i);
  }
  p.set_end_of_stream(eos);
  return p.SerializeAsString();
}

bool mcap_file(const fs::path& p, std::uint64_t chunk_size, int messages) {
  mcap::WriterOptions opt;
  opt.chunk_size = chunk_size;
  opt.chunk_max_age = std::chrono::nanoseconds(0);
  auto w = mcap::Writer::create(p.string(), opt);
  if (!w) return false;
  bool ok = (*w)->add_schema({1, "jointflow.recording.ImuSample", "protobuf", {1, 2, 3}}) &&
            (*w)->add_schema({2, "jointflow.recording.JointAngle", "protobuf", {4, 5}}) &&
            (*w)->add_channel({0, 1, "jointflow/imu", "protobuf", {{"sensor", "thigh"}}}) &&
            (*w)->add_channel({1, 2, "jointflow/angle", "protobuf", {}}) &&
            (*w)->add_metadata({"jointflow.config", {{"text", "sensor { id: \"a\" }"}}});
  for (int i = 0; ok && i < messages; ++i) {
    const mcap::Bytes payload(static_cast<std::size_t>(i % 17), static_cast<std::uint8_t>(i));
    const std::uint64_t t = 1'000'000'000ULL + 1'000'000ULL * static_cast<unsigned>(i);
    ok = bool((*w)->write(static_cast<std::uint16_t>(i % 2), static_cast<std::uint32_t>(i), t, t, payload.data(),
                          payload.size()));
  }
  return ok && (*w)->close();
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3 || std::string(argv[1]) == "--help") {
    std::fprintf(stderr, "usage: %s <udp_dir> <mcap_dir>\nwrites the generated fuzz seeds\n", argv[0]);
    return argc == 2 ? 0 : 2;
  }
  const fs::path udp = argv[1], mc = argv[2];
  fs::create_directories(udp);
  fs::create_directories(mc);
  put(udp / "one_reading", packet("a", 1, 0, false, 0.0));
  put(udp / "ten_readings", packet("b", 10, 100, false, 12.5));
  put(udp / "end_of_stream", packet("c", 2, 7, true, 0.0));
  put(udp / "empty_packet", packet("a", 0, 0, true, 0.0));
  put(udp / "unknown_sensor", packet("zz", 3, 0, false, 0.0));
  for (auto [name, chunk, n] : {std::tuple{"chunked", 256ULL, 40}, std::tuple{"unchunked", 0ULL, 5},
                                std::tuple{"empty", 4096ULL, 0}}) {
    const fs::path tmp = mc / (std::string(name) + ".tmp");
    if (!mcap_file(tmp, chunk, n)) {
      std::fprintf(stderr, "cannot write %s\n", tmp.c_str());
      return 1;
    }
    const std::string body = slurp(tmp);
    fs::remove(tmp);
    put(mc / (std::string(name) + "_crc"), std::string(1, '\0') + body);            // CRCs verified
    put(mc / (std::string(name) + "_nocrc_tolerant"), std::string(1, '\3') + body);  // neither
    put(mc / (std::string(name) + "_cut"), std::string(1, '\0') + body.substr(0, body.size() * 2 / 3));
  }
  return 0;
}
