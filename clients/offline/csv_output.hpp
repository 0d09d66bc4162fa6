#pragma once
// Buffered CSV output for jointflow-offline: the angle rows and the params rows.
//
// A named file is written as FILE.partial and renamed when the run succeeds, so a failed or
// interrupted run never leaves a truncated file that looks like a result.
#include <cstdio>
#include <string>

#include "jointflow/fusion.hpp"
#include "jointflow/params_update.hpp"
#include "jointflow/status.hpp"

namespace jointflow::offline {

class CsvOutput {
 public:
  CsvOutput() = default;
  CsvOutput(const CsvOutput&) = delete;
  CsvOutput& operator=(const CsvOutput&) = delete;
  ~CsvOutput();  // removes the partial file unless commit() succeeded

  // Empty path or "-": stdout. An I/O Status if the file cannot be created.
  Status open(const std::string& path);
  std::string& buffer() { return buf_; }  // append rows here, then call row_done()
  void row_done();                        // ends the row; flushes when the buffer is large
  Status commit();                        // flush, close, rename into place
  const std::string& path() const { return path_; }

 private:
  bool flush();
  std::FILE* f_ = nullptr;
  bool to_stdout_ = false;
  bool failed_ = false;
  std::string path_;
  std::string partial_;
  std::string buf_;
};

// The params CSV: one row per scheduled window (kind "window") plus each slip refit
// (kind "slip_refit"); check boundaries that change nothing are not written.
extern const char* const kParamsCsvHeader;

// A slip refit is a check boundary that installed new parameters. The fitter keeps reporting
// status SlipRefit on the check boundaries that follow one (the status of the parameters in
// use), so the version change is what tells an actual refit apart.
bool is_slip_refit(const ParamsUpdate& u, std::uint64_t previous_version);
bool params_row_wanted(const ParamsUpdate& u, std::uint64_t previous_version);
void append_params_row(std::string& out, const ParamsUpdate& u);

}  // namespace jointflow::offline
