#!/usr/bin/env python3
"""dds.imu_best_effort: live mode with BEST_EFFORT IMU samples; every loss is counted, and lockstep
refuses the option. One test per ctest entry: test_best_effort.py <test>.
live_best_effort: 2 x angles + unpaired + missing (the fusion's [end-of-stream]) = the samples the
  gateway published ([replay-stats]); the angle CSV has as many rows as the fusion counts.
Env: JF_BIN_DIR (built executables), JF_SOURCE_DIR (repo). DDS domain 49."""
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from harness import BIN, check, main, read_angles  # noqa: E402


def t_live_best_effort(run):
    # dds.imu_best_effort: live mode with BEST_EFFORT IMU samples. Best effort may lose samples on a
    # loaded machine; what must hold is that every loss is counted, that the first sample (the
    # gateway waits for the readers to match it) and the end-of-stream marker (the writer keeps its
    # samples alive at exit) arrive, and that parameters are fitted and adopted. Before those two
    # fixes, 2 of 5 runs beside 4 busy loops lost the end-of-stream marker and 1 of 7 the first sample.
    cfg = run.config("LIVE", gateway="source: SOURCE_SIM rate: 4 sim { duration_s: 30 rate_hz: 100 }",
                     dds_extra="imu_best_effort: true")
    fitter = run.start("fitter", "jointflow-fitter", "-c", cfg)
    fusion = run.start("fusion", "jointflow-fusion", "-c", cfg, "--angles-out", run.path("angles.csv"))
    fitter.wait_log("ready")
    fusion.wait_log("ready")
    gateway = run.start("gateway", "jointflow-gateway", "-c", cfg, "--wait-readers", "2")
    check(gateway.wait_exit(60) == 0, "gateway failed")
    # The gateway writes frames (the default layout); the consumers read both layouts.
    check("jointflow/imu_frame writer: BEST_EFFORT" in gateway.text()
          and all(f"{t} reader: BEST_EFFORT" in p.text() for p in (fusion, fitter)
                  for t in ("jointflow/imu", "jointflow/imu_frame")), "IMU endpoints are not BEST_EFFORT")
    published = gateway.summary("replay-stats")["samples"]
    check(published == 6000, f"the gateway published {published} IMU samples, expected 2 x 3000")
    fu = fusion.summary("end-of-stream", 20, joint="knee")
    angles, unpaired, missing = fu["angles"], fu["unpaired"], fu["missing"]
    fi = fitter.summary("end-of-stream", 20, joint="knee")
    check(fusion.stop(20) == 0 and fitter.stop(20) == 0, "fitter/fusion did not stop cleanly")
    rows = read_angles(run.path("angles.csv"))[1:]
    check(len(rows) == angles, f"fusion says {angles} angles, its CSV has {len(rows)}")
    check(float(rows[0][0]) == 0.0, f"the first sample was lost (first angle at t={rows[0][0]})")
    # Each published sample is in an angle (two per angle), unpaired (its partner was lost), invalid
    # or missing; in the fitter likewise (a fitted pair, unpaired or missing).
    check(2 * angles + unpaired + fu["invalid"] + missing == published,
          f"fusion: losses not accounted for: {fu} of {published} samples")
    check(2 * fi["samples"] + fi["unpaired"] + fi["missing"] == published,
          f"fitter: losses not accounted for: {fi} of {published} samples")
    check(missing <= 30, f"{missing} of 6000 IMU samples lost on loopback at 2 x 400 Hz (more than 0.5 %)")
    versions = {r[4] for r in rows}
    check(len(versions) > 1 and any(r[5] == "tracking" for r in rows), f"parameters never adopted ({versions})")
    # Lockstep refuses it: it needs every sample.
    bad = run.config("LOCKSTEP", dds_extra="imu_best_effort: true")
    r = subprocess.run([os.path.join(BIN, "jointflow-fitter"), "-c", bad], capture_output=True, text=True, timeout=20)
    check(r.returncode == 2 and "dds.imu_best_effort: mode LOCKSTEP needs every IMU sample" in r.stderr,
          f"lockstep + best effort accepted or unclear: {r.stderr!r}")
    print(f"{len(rows)} angles, {missing} IMU samples missing, {unpaired} unpaired, "
          f"versions {sorted(versions, key=int)[-1]}")


TESTS = {
    "live_best_effort": (t_live_best_effort, 49),
}

if __name__ == "__main__":
    sys.exit(main(TESTS))
