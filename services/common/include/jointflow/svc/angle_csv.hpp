#pragma once
// Angle CSV files in jointflow-offline's exact format (core io::append_angle_csv_row), one per
// joint, so a service run can be compared to the offline tool bit for bit.
#include <cstdio>
#include <map>
#include <string>

#include "jointflow/fusion.hpp"
#include "jointflow/status.hpp"

namespace jointflow::svc {

class AngleCsvFiles {
 public:
  // `pattern` may contain "{joint}"; without it, only a single joint may be written.
  explicit AngleCsvFiles(std::string pattern) : pattern_(std::move(pattern)) {}
  ~AngleCsvFiles();
  // Opens every joint's file up front (so errors show at start): Ok, or InvalidArgument (several
  // joints without "{joint}") / IoError (a file that cannot be written), naming the path.
  Status open(const std::vector<std::string>& joints);
  void write(const std::string& joint, const AngleOutput& a);
  void flush();

 private:
  std::string pattern_;
  std::map<std::string, std::FILE*> files_;
  std::string line_;
};

}  // namespace jointflow::svc
