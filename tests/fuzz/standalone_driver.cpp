// A libFuzzer-compatible main for builds without libFuzzer (gcc, or -DJOINTFLOW_FUZZ_ENGINE=
// standalone): runs every input given (files, or every file of a directory), then a seeded
// mutation loop over them (bit flips, byte edits, inserts, deletes, duplicated ranges, splices
// and a few boundary tokens) until -runs or -max_total_time is reached. No coverage feedback: it
// finds less than libFuzzer, but it needs nothing but a C++ compiler. Understood flags: -runs=N,
// -max_total_time=S, -seed=N, -max_len=N; other -flags are ignored. Exit 0, or the crash.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return Bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void mutate(Bytes& b, const std::vector<Bytes>& corpus, std::mt19937_64& rng, std::size_t max_len) {
  static const char* const kTokens[] = {"0", "-1", "1e308", "-1e308", "nan", "inf", "2147483647",
                                        "9223372036854775807", "\n", ",", "\"", "{", "}", ":", "\xff",
                                        std::string(1, '\0').c_str()};
  const int ops = 1 + static_cast<int>(rng() % 8);
  for (int k = 0; k < ops; ++k) {
    const std::size_t n = b.size();
    switch (rng() % 7) {
      case 0:
        if (n) b[rng() % n] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
        break;
      case 1:
        if (n) b[rng() % n] = static_cast<std::uint8_t>(rng());
        break;
      case 2:
        b.insert(b.begin() + static_cast<long>(n ? rng() % (n + 1) : 0), static_cast<std::uint8_t>(rng()));
        break;
      case 3:
        if (n) {
          const std::size_t at = rng() % n, len = 1 + rng() % std::min<std::size_t>(n - at, 64);
          b.erase(b.begin() + static_cast<long>(at), b.begin() + static_cast<long>(at + len));
        }
        break;
      case 4:
        if (n) {
          const std::size_t at = rng() % n, len = 1 + rng() % std::min<std::size_t>(n - at, 64);
          const Bytes piece(b.begin() + static_cast<long>(at), b.begin() + static_cast<long>(at + len));
          b.insert(b.begin() + static_cast<long>(rng() % (b.size() + 1)), piece.begin(), piece.end());
        }
        break;
      case 5: {
        const std::string t = kTokens[rng() % (sizeof kTokens / sizeof *kTokens)];
        b.insert(b.begin() + static_cast<long>(n ? rng() % (n + 1) : 0), t.begin(), t.end());
        break;
      }
      default:
        if (!corpus.empty()) {
          const Bytes& o = corpus[rng() % corpus.size()];
          if (!o.empty()) {
            const std::size_t at = rng() % o.size(), len = 1 + rng() % (o.size() - at);
            b.insert(b.begin() + static_cast<long>(n ? rng() % (n + 1) : 0), o.begin() + static_cast<long>(at),
                     o.begin() + static_cast<long>(at + len));
          }
        }
    }
  }
  if (b.size() > max_len) b.resize(max_len);
}

}  // namespace

int main(int argc, char** argv) {
  long long runs = -1;
  double max_time = 0.0;
  std::uint64_t seed = 1;
  std::size_t max_len = 1 << 16;
  std::vector<Bytes> corpus;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("-runs=", 0) == 0) runs = std::stoll(a.substr(6));
    else if (a.rfind("-max_total_time=", 0) == 0) max_time = std::stod(a.substr(16));
    else if (a.rfind("-seed=", 0) == 0) seed = std::stoull(a.substr(6));
    else if (a.rfind("-max_len=", 0) == 0) max_len = std::stoull(a.substr(9));
    else if (!a.empty() && a[0] == '-') continue;
    else if (std::filesystem::is_directory(a)) {
      for (const auto& e : std::filesystem::recursive_directory_iterator(a))
        if (e.is_regular_file()) corpus.push_back(slurp(e.path()));
    } else {
      corpus.push_back(slurp(a));
    }
  }
  for (const Bytes& b : corpus) LLVMFuzzerTestOneInput(b.data(), b.size());
  std::printf("standalone fuzz driver: %zu inputs replayed\n", corpus.size());
  if (runs < 0 && max_time <= 0.0) runs = 0;
  std::mt19937_64 rng(seed);
  const auto t0 = std::chrono::steady_clock::now();
  long long done = 0;
  for (; runs < 0 || done < runs; ++done) {
    if (max_time > 0.0 && (done & 63) == 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > max_time)
      break;
    Bytes b = corpus.empty() ? Bytes{} : corpus[rng() % corpus.size()];
    mutate(b, corpus, rng, max_len);
    LLVMFuzzerTestOneInput(b.data(), b.size());
  }
  std::printf("standalone fuzz driver: %lld mutated inputs (seed %llu), no crash\n", done,
              static_cast<unsigned long long>(seed));
  return 0;
}
