#pragma once
// The exit codes of every jointflow executable, in one table (README.md, "Exit codes"). A script or
// a systemd unit can act on them: 2 will not get better by restarting, 3 and 4 may.
namespace jointflow::exit_code {

inline constexpr int kOk = 0;        // done: everything asked for was produced
inline constexpr int kFailure = 1;   // a failure while running: an output not written, an I/O error
                                     // mid-run, an evaluation that failed; jointflow-ctl: command rejected
inline constexpr int kUsage = 2;     // found before any work starts: a bad option, a missing or invalid
                                     // config or input file, an out-of-range field: fix the command
inline constexpr int kDds = 3;       // DDS setup failed (participant, topic, reader or writer)
inline constexpr int kStalled = 4;   // a peer never answered: lockstep stalled (a boundary's
                                     // parameters or a reader's progress did not come within the
                                     // wait), jointflow-ctl: no fusion answered in time
inline constexpr int kForced = 130;  // a third stop signal, or the shutdown took too long

}  // namespace jointflow::exit_code
