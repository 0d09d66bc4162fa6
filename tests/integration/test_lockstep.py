#!/usr/bin/env python3
"""Lockstep replay of a recording through gateway -> fitter -> fusion equals jointflow-offline bit for
bit, in every IMU layout. One test per ctest entry: test_lockstep.py <test>.
lockstep_recording: the bundled 125 Hz recording (check grid 31 samples).
lockstep_simulated: a 60 s jointflow-sim file at 100 Hz, 1 deg soft-tissue wobble and a 50 deg thigh slip at
  30 s, which the block check misses and the window's refit finds (ParameterFitter::slip_in_window: the slip
  refit's update then re-anchors 5 s back in the fusion's history, live as offline).
lockstep_batch_ticks: ImuFrames of 7 ticks each (gateway.batch_ticks): batching changes no bit.
lockstep_per_reading: the older layout, one ImuSample per reading (gateway.imu_layout PER_READING).
Each checks the angle CSV against jointflow-offline and the counts of the [end-of-stream] lines
(lockstep_fixture.check_lockstep_joint); the layout and frame count from the gateway's
[replay-stats] line.
Env: JF_BIN_DIR (built executables), JF_SOURCE_DIR (repo). DDS domains 41, 42, 211, 212."""
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from harness import BIN, check, main  # noqa: E402
from lockstep_fixture import REC, check_lockstep_joint, grid_samples, lockstep_pipeline  # noqa: E402


def t_lockstep_recording(run):
    _, fitter, fusion = lockstep_pipeline(run, [(REC, "thigh", "shank")], [("knee", "thigh", "shank")],
                                          ("thigh", "shank"))
    # 125 Hz: the grid derived from the rate is 31 samples (0.25 s), the window 620.
    check(grid_samples(REC) == 31, "openaxes_circle-100 is a 125 Hz recording")
    check_lockstep_joint(run, fitter, fusion, "knee", REC)


def t_lockstep_simulated(run):
    sim_csv = run.path("sim.csv")
    r = subprocess.run([os.path.join(BIN, "jointflow-sim"), "--out", sim_csv, "--duration", "60", "--rate", "100",
                        "--seed", "3", "--wobble", "1", "--slip", "T:30:50"], capture_output=True, text=True,
                       timeout=120)
    check(r.returncode == 0, f"jointflow-sim failed: {r.stderr}")
    # The case this covers: one slip refit, from the window's refit (jointflow-offline --params-out).
    params = run.path("params.csv")
    r = subprocess.run([os.path.join(BIN, "jointflow-offline"), sim_csv, "-o", run.path("offline-params-run.csv"),
                        "-q", "--params-out", params], capture_output=True, text=True, timeout=300)
    check(r.returncode == 0, f"jointflow-offline failed: {r.stderr}")
    slips = [ln.split(",") for ln in open(params).read().splitlines() if ",slip_refit," in ln]
    # columns: index, kind, window_index, boundary_sample, t_begin, t_end, ...
    check(len(slips) == 1 and slips[0][1] == "window" and float(slips[0][5]) > 34.9,
          f"expected one slip refit, at the scheduled window of 35 s (the window's refit found it): {slips}")
    _, fitter, fusion = lockstep_pipeline(run, [(sim_csv, "thigh", "shank")], [("knee", "thigh", "shank")],
                                          ("thigh", "shank"))
    check_lockstep_joint(run, fitter, fusion, "knee", sim_csv)


def t_lockstep_batch_ticks(run):
    # ImuFrames of 7 ticks x 2 sensors: the batching (and the partial frame flushed whenever the
    # gateway waits for its consumers, and at the end) must not change one bit of the angles.
    # 7 divides neither the rows nor the window.
    gateway, fitter, fusion = lockstep_pipeline(run, [(REC, "thigh", "shank")], [("knee", "thigh", "shank")],
                                                ("thigh", "shank"), gateway_extra="batch_ticks: 7")
    st = gateway.summary("replay-stats")
    print(st)
    rows = len(open(REC).read().splitlines()) - 1
    check((st["layout"], st["batch_ticks"], st["samples"], st["write_failures"]) == ("frames", 7, 2 * rows, 0),
          f"expected frames of 7 ticks, {2 * rows} samples, no write failure: {st}")
    # rows / 7 full frames, plus a partial one each time the gateway waits for its consumers (at
    # most once per 32-row progress report: rows / 32) and the end-of-stream frame. Unbatched
    # frames would be `rows`.
    check(rows // 7 <= st["frames"] <= rows // 7 + rows // 32 + 2, f"not batched 7 ticks per frame: {st}")
    check_lockstep_joint(run, fitter, fusion, "knee", REC)


def t_lockstep_per_reading(run):
    # The layout before frames (one ImuSample per reading, keyed by sensor id) is kept as an option;
    # the consumers still take it, and lockstep still equals jointflow-offline.
    gateway, fitter, fusion = lockstep_pipeline(run, [(REC, "thigh", "shank")], [("knee", "thigh", "shank")],
                                                ("thigh", "shank"), gateway_extra="imu_layout: IMU_LAYOUT_PER_READING")
    st = gateway.summary("replay-stats")
    rows = len(open(REC).read().splitlines()) - 1
    check((st["layout"], st["frames"], st["samples"], st["write_failures"]) == ("per_reading", 0, 2 * rows, 0),
          f"expected one sample per reading ({2 * rows}), no frame, no write failure: {st}")
    check_lockstep_joint(run, fitter, fusion, "knee", REC)


TESTS = {
    "lockstep_recording": (t_lockstep_recording, 41),
    "lockstep_simulated": (t_lockstep_simulated, 42),
    "lockstep_batch_ticks": (t_lockstep_batch_ticks, 211),
    "lockstep_per_reading": (t_lockstep_per_reading, 212),
}

if __name__ == "__main__":
    sys.exit(main(TESTS))
