#!/usr/bin/env python3
"""Live adoption by sample identity (issue 9, section 2): after the fitter was stopped (SIGSTOP)
and continued, or after a gateway restart followed by a fitter restart, the fusion must adopt the
fitter's new parameters and its angles must leave `stale` (they used to stay stale for good: the
fitter's sample index was mapped through first_seq, as if no sample was ever lost).
    test_live_adoption.py fitter_stopped | gateway_and_fitter_restart
Env: JF_BIN_DIR, JF_SOURCE_DIR."""
import os
import signal
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from harness import check, main, read_angles, received_sessions, versions_change_only_at_boundaries  # noqa: E402

SIM = "source: SOURCE_SIM rate: 4 sim { duration_s: 60 rate_hz: 100 }"  # 6000 samples in 15 s


def check_recovers(rows, what):
    """Stale while the fitter was away, tracking again after, never stale again; versions never go back."""
    status = [r[5] for r in rows]
    check("stale" in status, f"{what}: the angles never went stale (the test did not take the fitter away)")
    last_stale = len(status) - 1 - status[::-1].index("stale")
    tracking_after = [i for i in range(last_stale + 1, len(rows)) if status[i] in ("tracking", "held")]
    check(tracking_after, f"{what}: still stale at the end (last stale sample {last_stale} of {len(rows)})")
    first_stale = status.index("stale")
    stale_span = last_stale - first_stale + 1
    # After recovery the rest of the run (>= 1000 samples here) must be live.
    check(len(rows) - last_stale > 1000, f"{what}: stale until sample {last_stale} of {len(rows)}")
    versions = [int(r[4]) for r in rows]
    check(all(b >= a for a, b in zip(versions, versions[1:])), f"{what}: params_version went back")
    err = versions_change_only_at_boundaries([[]] + rows)
    check(err is None, err)
    print(f"{what}: stale from sample {first_stale} to {last_stale} ({stale_span} samples), "
          f"tracking from {tracking_after[0]}, {len(rows)} angles, last version {versions[-1]}")


def t_fitter_stopped(run):
    # 90 s (9000 samples, 22.5 s): after SIGCONT the fitter works through its backlog
    # (5 s measured on a 2-core machine loaded by parallel builds), stale until it has caught up.
    cfg = run.config("LIVE", gateway="source: SOURCE_SIM rate: 4 sim { duration_s: 90 rate_hz: 100 }")
    fitter = run.start("fitter", "jointflow-fitter", "-c", cfg)
    fusion = run.start("fusion", "jointflow-fusion", "-c", cfg, "--exit-at-end", "--angles-out", run.path("angles.csv"))
    fitter.wait_log("ready")
    fusion.wait_log("ready")
    gateway = run.start("gateway", "jointflow-gateway", "-c", cfg, "--wait-readers", "2")
    fitter.summary("params", 30, joint="knee", version=2)
    # 6 s at 400 samples/s: more than the IMU topic's 2000-sample history, so the stopped fitter
    # loses samples that the fusion has (its sample count no longer matches the fusion's).
    fitter.p.send_signal(signal.SIGSTOP)
    time.sleep(6.0)
    fitter.p.send_signal(signal.SIGCONT)
    check(gateway.wait_exit(60) == 0, "gateway failed")
    check(fusion.wait_exit(30) == 0, "fusion failed")
    check(fitter.stop() == 0, "fitter did not stop cleanly")
    rows = read_angles(run.path("angles.csv"))[1:]
    check(len(rows) == 9000, f"expected 9000 angles, got {len(rows)}")
    check_recovers(rows, "fitter stopped 6 s")


def t_gateway_and_fitter_restart(run):
    cfg = run.config("LIVE", gateway=SIM)
    fitter = run.start("fitter", "jointflow-fitter", "-c", cfg)
    fusion = run.start("fusion", "jointflow-fusion", "-c", cfg, "--exit-at-end", "--angles-out", run.path("angles.csv"))
    fitter.wait_log("ready")
    fusion.wait_log("ready")
    gw1 = run.start("gateway1", "jointflow-gateway", "-c", cfg, "--wait-readers", "2")
    fitter.summary("params", 30, joint="knee", version=2)
    time.sleep(1.0)
    run.killed = True  # the gateway crashes (SIGKILL: no end of stream, segments left)
    gw1.kill()
    check(fitter.stop() == 0, "fitter did not stop cleanly")
    time.sleep(1.0)
    # The new gateway starts its sequence numbers and (simulated) clock from 0 again.
    gw2 = run.start("gateway2", "jointflow-gateway", "-c", cfg, "--wait-readers", "1")
    time.sleep(2.0)
    fitter2 = run.start("fitter2", "jointflow-fitter", "-c", cfg)
    check(gw2.wait_exit(60) == 0, "gateway2 failed")
    check(fusion.wait_exit(30) == 0, "fusion failed")
    check(fitter2.stop() == 0, "fitter2 did not stop cleanly")
    rows = read_angles(run.path("angles.csv"))[1:]
    check(len(rows) > 6000, f"expected more than one run's 6000 angles, got {len(rows)}")
    check_recovers(rows, "gateway restart, then fitter restart")
    sessions = received_sessions(fusion, "knee")
    check(len(sessions) == 2, f"expected parameters from 2 fitter sessions, one after the other: {sessions}")


TESTS = {
    "fitter_stopped": (t_fitter_stopped, 124),
    "gateway_and_fitter_restart": (t_gateway_and_fitter_restart, 125),
}

if __name__ == "__main__":
    sys.exit(main(TESTS))
