#include "jointflow/warm_start.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include "jointflow/io/interchange_csv.hpp"

namespace jointflow {

namespace {

constexpr std::size_t kMaxFileBytes = 64 * 1024;
constexpr const char* kMagic = "jointflow-params";

std::vector<std::string> split_words(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  std::string w;
  while (in >> w) out.push_back(w);
  return out;
}

bool parse_finite(const std::string& s, double& v) {
  const char* b = s.data();
  const char* e = b + s.size();
  if (b != e && *b == '+') ++b;
  const auto r = std::from_chars(b, e, v);
  return r.ec == std::errc() && r.ptr == e && std::isfinite(v);
}

}  // namespace

Result<WarmStart> parse_params_text(const std::string& text, const std::string& where) {
  WarmStart w;
  w.enabled = true;
  bool seen_magic = false, seen_joint = false;
  bool seen[5] = {false, false, false, false, false};  // j_t j_s o_t o_s cost_j
  const char* names[5] = {"j_t", "j_s", "o_t", "o_s", "cost_j"};
  std::istringstream in(text);
  std::string line;
  std::size_t n = 0;
  auto err = [&](const std::string& field, const std::string& msg) {
    return Status::parse(where + ":" + std::to_string(n) + ": " + field + ": " + msg);
  };
  while (std::getline(in, line)) {
    ++n;
    if (const std::size_t hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    const std::vector<std::string> words = split_words(line);
    if (words.empty()) continue;
    const std::string& key = words[0];
    if (!seen_magic) {
      if (key != kMagic) return err(key, std::string("the first line must be '") + kMagic + " 1'");
      if (words.size() != 2 || words[1] != "1") return err(key, "unsupported version (this reader knows 1)");
      seen_magic = true;
      continue;
    }
    if (key == "joint") {
      if (seen_joint) return err(key, "given twice");
      if (words.size() != 2 || words[1].size() > 64) return err(key, "expected one id of at most 64 characters");
      w.joint = words[1];
      seen_joint = true;
      continue;
    }
    int f = -1;
    for (int i = 0; i < 5; ++i)
      if (key == names[i]) f = i;
    if (f < 0) return err(key, "unknown field (expected joint, j_t, j_s, o_t, o_s, cost_j)");
    if (seen[f]) return err(key, "given twice");
    seen[f] = true;
    const std::size_t want = f == 4 ? 1 : 3;
    if (words.size() != want + 1) return err(key, "expected " + std::to_string(want) + " number(s)");
    double v[3] = {0, 0, 0};
    for (std::size_t i = 0; i < want; ++i)
      if (!parse_finite(words[i + 1], v[i])) return err(key, "'" + words[i + 1] + "' is not a finite number");
    if (f == 4) {
      if (!(v[0] >= 0.0 && v[0] <= 10.0)) return err(key, "must be in [0, 10] rad/s");
      w.cost_j = v[0];
      continue;
    }
    Vec3 x(v[0], v[1], v[2]);
    if (f <= 1) {
      const double norm = x.norm();
      if (!(norm >= 0.5 && norm <= 2.0)) return err(key, "an axis must have a norm in [0.5, 2] (it is normalised)");
      x /= norm;
      (f == 0 ? w.params.j_t : w.params.j_s) = x;
    } else {
      if (!(x.cwiseAbs().maxCoeff() <= 1.0)) return err(key, "each component must be in [-1, 1] m");
      (f == 2 ? w.params.o_t : w.params.o_s) = x;
    }
  }
  if (!seen_magic) return Status::parse(where + ": empty file (expected '" + kMagic + " 1')");
  for (int i = 0; i < 5; ++i)
    if (!seen[i]) return Status::parse(where + ":" + std::to_string(n) + ": " + names[i] + ": missing");
  return w;
}

Result<WarmStart> read_params_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return Status::io(path + ": cannot open the params file");
  std::string text;
  text.resize(kMaxFileBytes + 1);
  f.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(f.gcount()));
  if (text.size() > kMaxFileBytes) return Status::parse(path + ": larger than 64 KiB: not a params file");
  return parse_params_text(text, path);
}

std::string format_params(const WarmStart& w) {
  std::string out = std::string(kMagic) + " 1\n";
  out += "# written by jointflow; j unit (sensor frame), o in m, cost_j in rad/s\n";
  if (!w.joint.empty()) out += "joint " + w.joint + "\n";
  auto vec = [&](const char* name, const Vec3& v) {
    out += name;
    for (int i = 0; i < 3; ++i) {
      out += ' ';
      io::append_double_shortest(out, v[i]);
    }
    out += '\n';
  };
  vec("j_t", w.params.j_t);
  vec("j_s", w.params.j_s);
  vec("o_t", w.params.o_t);
  vec("o_s", w.params.o_s);
  out += "cost_j ";
  io::append_double_shortest(out, w.cost_j);
  out += '\n';
  return out;
}

Status write_params_file(const std::string& path, const WarmStart& w) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) return Status::io(tmp + ": cannot write the params file");
    const std::string text = format_params(w);
    f.write(text.data(), static_cast<std::streamsize>(text.size()));
    f.flush();
    if (!f) return Status::io(tmp + ": write failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) return Status::io(path + ": cannot rename " + tmp + " over it");
  return Status::ok();
}

}  // namespace jointflow
