#pragma once
// The DDS-free subcommands of jointflow-record: info, recover, export. Each returns the process
// exit code (0 ok, 1 failure) after printing its result or a one-line error.
#include <cstdint>
#include <string>

namespace jointflow::record {

int run_info(const std::string& path);
int run_recover(const std::string& in, const std::string& out);

struct ExportOptions {
  std::string input;
  std::string csv_out;     // interchange CSV (one joint's sensor pair)
  std::string angles_out;  // angle CSV in jointflow-offline's format; "{joint}" = one per joint
  std::string params_out;  // parameters CSV in jointflow-offline's --params-out format; "{joint}" too
  std::string joint;       // joint id from the embedded config
  std::string proximal, distal;  // sensor ids, overriding the joint's
  std::int64_t pair_tolerance_ns = -1;  // -1 = the embedded config's (default 2 ms)
};
int run_export(const ExportOptions& opt);

}  // namespace jointflow::record
