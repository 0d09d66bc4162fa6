// jointflow-record: record jointflow's DDS topics to MCAP, and work with the files.
//   jointflow-record [record] --config FILE [-o OUT.mcap] [--topic T]... [--split-size MB] ...
//   jointflow-record info FILE
//   jointflow-record recover IN OUT
//   jointflow-record export FILE [--csv OUT] [--angles OUT] [--params OUT] [--joint ID | --proximal S --distal S]
#include <CLI/CLI.hpp>

#include <cstring>
#include <string>
#include <vector>

#include "file_commands.hpp"
#include "jointflow/svc/process.hpp"
// Declarations only (no DDS): the options are parsed even when recording is not built in.
#include "recorder.hpp"

int main(int argc, char** argv) {
  using namespace jointflow;
  // `record` is the default subcommand: insert it when the first argument is not a subcommand.
  std::vector<std::string> args(argv, argv + argc);
  const char* subs[] = {"record", "info", "recover", "export", "-h", "--help"};
  bool has_sub = false;
  if (args.size() > 1)
    for (const char* s : subs) has_sub = has_sub || args[1] == s;
  if (!has_sub) args.insert(args.begin() + 1, "record");
  std::vector<char*> av;
  for (auto& a : args) av.push_back(a.data());
  int ac = int(av.size());

  CLI::App app{"jointflow-record: record jointflow topics to MCAP files (Protobuf messages, crash-safe), "
               "inspect, recover and export them"};
  app.require_subcommand(1);

  record::RecordOptions ro;
  auto* rec = app.add_subcommand("record", "record DDS topics to MCAP (the default subcommand)");
  svc::add_common_options(*rec, ro.common, true);
  rec->add_option("-o,--output", ro.output, "output file (with splitting: OUT_000.mcap, OUT_001.mcap, ...)")
      ->capture_default_str();
  rec->add_option("--topic", ro.topics,
                  "record this topic (repeatable); default: jointflow/imu, params, boundary, angle");
  rec->add_option("--topic-regex", ro.topic_regex, "keep only topics whose whole name matches this regex");
  rec->add_option("--duration", ro.duration_s, "stop after this many seconds (0 = until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  rec->add_option("--chunk-interval", ro.chunk_max_age_s,
                  "close and write a chunk at least this often, s (a SIGKILL loses at most this much)")
      ->check(CLI::Range(0.01, 1.0))
      ->capture_default_str();
  double chunk_kib = double(ro.chunk_size) / 1024.0;
  rec->add_option("--chunk-size", chunk_kib, "close a chunk when it holds this many KiB")
      ->check(CLI::Range(1.0, 1048576.0))
      ->capture_default_str();
  double split_mib = 0;
  rec->add_option("--split-size", split_mib, "start a new file after this many MiB (0 = never)")
      ->check(CLI::NonNegativeNumber);
  rec->add_option("--split-duration", ro.split_seconds, "start a new file after this many seconds (0 = never)")
      ->check(CLI::NonNegativeNumber);
  rec->add_flag("--fsync", ro.fsync, "fdatasync every chunk (survives power loss, not only a kill)");

  std::string info_file;
  auto* info = app.add_subcommand("info", "show duration, topics, counts, rates, sequence gaps and checks");
  info->add_option("file", info_file, "MCAP file")->required();

  std::string rin, rout;
  auto* recover = app.add_subcommand("recover", "rewrite a truncated or damaged file into a complete one");
  recover->add_option("input", rin, "damaged or truncated MCAP file")->required();
  recover->add_option("output", rout, "new complete MCAP file")->required();

  record::ExportOptions eo;
  auto* exp = app.add_subcommand("export", "export to the interchange CSV, angle CSVs and/or parameters CSVs");
  exp->add_option("file", eo.input, "MCAP file")->required();
  exp->add_option("--csv", eo.csv_out, "interchange CSV of one joint's sensor pair (jointflow-offline input)");
  exp->add_option("--angles", eo.angles_out,
                  "angle CSV in jointflow-offline's format; '{joint}' in the name writes one per joint");
  exp->add_option("--params", eo.params_out,
                  "parameters CSV in jointflow-offline's --params-out format (scheduled windows and slip refits; "
                  "axis_info nan in recordings older than its field); '{joint}' in the name writes one per joint");
  exp->add_option("--joint", eo.joint, "joint id (sensors from the config embedded in the recording)");
  exp->add_option("--proximal", eo.proximal, "proximal (T) sensor id, overriding the joint's");
  exp->add_option("--distal", eo.distal, "distal (S) sensor id, overriding the joint's");
  exp->add_option("--pair-tolerance-ns", eo.pair_tolerance_ns,
                  "max timestamp difference of a pair (default: the config's, else 2 ms)");

  JF_PARSE_CLI(app, ac, av.data());

  if (*info) return record::run_info(info_file);
  if (*recover) return record::run_recover(rin, rout);
  if (*exp) return record::run_export(eo);
#ifdef JOINTFLOW_RECORD_DDS
  if (!svc::setup_logging("jointflow-record", ro.common.log_level)) {
    std::fprintf(stderr, "jointflow-record: unknown --log-level '%s'\n", ro.common.log_level.c_str());
    return 2;
  }
  svc::install_shutdown_handlers();
  ro.chunk_size = std::uint64_t(chunk_kib * 1024.0);
  ro.split_bytes = std::uint64_t(split_mib * 1024.0 * 1024.0);
  for (int i = 0; i < argc; ++i) ro.command_line += std::string(i ? " " : "") + argv[i];
  return record::run_record(ro);
#else
  std::fprintf(stderr, "jointflow-record: built without DDS (JOINTFLOW_BUILD_DDS=OFF): only info, recover "
                       "and export are available\n");
  return 2;
#endif
}
