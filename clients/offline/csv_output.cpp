#include "csv_output.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>

#include "jointflow/io/interchange_csv.hpp"

namespace jointflow::offline {

namespace {
constexpr std::size_t kFlushBytes = 1 << 20;
}

CsvOutput::~CsvOutput() {
  if (f_ != nullptr && !to_stdout_) {
    std::fclose(f_);
    std::remove(partial_.c_str());
  }
}

Status CsvOutput::open(const std::string& path) {
  path_ = path;
  if (path.empty() || path == "-") {
    to_stdout_ = true;
    f_ = stdout;
    path_ = "(stdout)";
    return Status::ok();
  }
  partial_ = path + ".partial";
  f_ = std::fopen(partial_.c_str(), "wb");
  if (f_ == nullptr) {
    return Status::io(path + ": cannot create: " + std::strerror(errno));
  }
  buf_.reserve(kFlushBytes + 4096);
  return Status::ok();
}

void CsvOutput::row_done() {
  buf_ += '\n';
  if (buf_.size() >= kFlushBytes) flush();
}

bool CsvOutput::flush() {
  if (buf_.empty() || failed_) return !failed_;
  if (std::fwrite(buf_.data(), 1, buf_.size(), f_) != buf_.size()) failed_ = true;
  buf_.clear();
  return !failed_;
}

Status CsvOutput::commit() {
  flush();
  if (to_stdout_) {
    if (std::fflush(stdout) != 0 || failed_) {
      return Status::io("write error on stdout");
    }
    return Status::ok();
  }
  const bool close_failed = std::fclose(f_) != 0;
  f_ = nullptr;
  if (failed_ || close_failed) {
    std::remove(partial_.c_str());
    return Status::io(path_ + ": write error (disk full?)");
  }
  if (std::rename(partial_.c_str(), path_.c_str()) != 0) {
    const Status s = Status::io(path_ + ": cannot rename " + partial_ + " into place: " + std::strerror(errno));
    std::remove(partial_.c_str());
    return s;
  }
  return Status::ok();
}

const char* const kParamsCsvHeader =
    "index,kind,window_index,boundary_sample,t_begin,t_end,fit_first_sample,fit_last_sample,"
    "j_t_x,j_t_y,j_t_z,j_s_x,j_s_y,j_s_z,o_t_x,o_t_y,o_t_z,o_s_x,o_s_y,o_s_z,"
    "cost_j,cost_o,axis_info,status,version,slip_sample,note";

bool is_slip_refit(const ParamsUpdate& u, std::uint64_t previous_version) {
  return u.status == FitStatus::SlipRefit && u.version != previous_version;
}

bool params_row_wanted(const ParamsUpdate& u, std::uint64_t previous_version) {
  return u.kind == BoundaryKind::Window || is_slip_refit(u, previous_version);
}

namespace {

void append_num(std::string& out, double v) {
  out += ',';
  io::append_double_17g(out, v);
}

void append_vec(std::string& out, const Vec3& v, bool valid) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < 3; ++i) append_num(out, valid ? v[i] : nan);
}

// Notes are free text: quote when they hold a comma, quote or line break (RFC 4180).
void append_text(std::string& out, const std::string& s) {
  out += ',';
  if (s.find_first_of(",\"\n\r") == std::string::npos) {
    out += s;
    return;
  }
  out += '"';
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
}

}  // namespace

void append_params_row(std::string& out, const ParamsUpdate& u) {
  out += std::to_string(u.boundary_index);
  out += u.kind == BoundaryKind::Window ? ",window" : ",slip_refit";
  out += ',' + std::to_string(u.window_index);
  out += ',' + std::to_string(u.boundary_sample);
  append_num(out, u.t_begin);
  append_num(out, u.t_end);
  out += ',' + std::to_string(u.fit_first_sample);
  out += ',' + std::to_string(u.fit_last_sample);
  append_vec(out, u.params.j_t, u.has_params);
  append_vec(out, u.params.j_s, u.has_params);
  append_vec(out, u.params.o_t, u.has_params);
  append_vec(out, u.params.o_s, u.has_params);
  append_num(out, u.cost_j);
  append_num(out, u.cost_o);
  append_num(out, u.axis_info);
  out += ',';
  out += to_string(u.status);
  out += ',' + std::to_string(u.version);
  out += ',' + std::to_string(u.slip_sample);
  append_text(out, u.note);
}

}  // namespace jointflow::offline
