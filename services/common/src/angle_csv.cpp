#include "jointflow/svc/angle_csv.hpp"

#include "jointflow/io/interchange_csv.hpp"

namespace jointflow::svc {

AngleCsvFiles::~AngleCsvFiles() {
  for (auto& [j, f] : files_) std::fclose(f);
}

Status AngleCsvFiles::open(const std::vector<std::string>& joints) {
  const auto pos = pattern_.find("{joint}");
  if (pos == std::string::npos && joints.size() > 1)
    return Status::invalid("--angles-out: several joints need a {joint} placeholder in '" + pattern_ + "'");
  for (const auto& j : joints) {
    std::string path = pattern_;
    if (pos != std::string::npos) path.replace(pos, 7, j);
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (!f) return Status::io(path + ": cannot open for writing");
    std::fprintf(f, "%s\n", io::kAngleCsvHeader);
    files_[j] = f;
  }
  return Status::ok();
}

void AngleCsvFiles::write(const std::string& joint, const AngleOutput& a) {
  auto it = files_.find(joint);
  if (it == files_.end()) return;
  line_.clear();
  io::append_angle_csv_row(line_, a);
  line_ += '\n';
  std::fwrite(line_.data(), 1, line_.size(), it->second);
}

void AngleCsvFiles::flush() {
  for (auto& [j, f] : files_) std::fflush(f);
}

}  // namespace jointflow::svc
