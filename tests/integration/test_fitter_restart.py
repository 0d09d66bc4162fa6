#!/usr/bin/env python3
"""A fitter killed (SIGKILL) in live mode and restarted: the fusion keeps publishing angles, marks
them stale while no fitter runs, and adopts the new fitter session's parameters. One test per
ctest entry: test_fitter_restart.py <test>.
fitter_killed: simulator at 4x real time; the fitter is down for 3 s. Asserts on the angle CSV
  (status and params_version columns).
fitter_killed_repeatedly: the fitter SIGKILLed and restarted 8 times under one gateway (4 x 500 Hz,
  4000 samples/s): every restarted fitter must receive data (publish its first parameters). Over
  shared memory a restarted process used to get the dead one's SHM port number, which a writer
  could keep pushing into (docs/ARCHITECTURE.md, "Shared memory after a SIGKILL").
Env: JF_BIN_DIR (built executables), JF_SOURCE_DIR (repo). DDS domains 44 and 223."""
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from harness import check, main, read_angles, received_sessions, versions_change_only_at_boundaries  # noqa: E402


def t_fitter_killed(run):
    # Live mode, simulator in 4x real time (60 s -> 15 s). SIGKILL the fitter mid-run, restart it.
    cfg = run.config("LIVE", gateway="source: SOURCE_SIM rate: 4 sim { duration_s: 60 rate_hz: 100 }")
    fitter = run.start("fitter", "jointflow-fitter", "-c", cfg)
    fusion = run.start("fusion", "jointflow-fusion", "-c", cfg, "--exit-at-end", "--angles-out", run.path("angles.csv"))
    fitter.wait_log("ready")
    fusion.wait_log("ready")
    gateway = run.start("gateway", "jointflow-gateway", "-c", cfg, "--wait-readers", "2")
    fitter.summary("params", 30, joint="knee", version=2)
    time.sleep(0.5)
    run.killed = True
    fitter.kill()
    t_kill = time.time()
    time.sleep(3.0)
    fitter2 = run.start("fitter2", "jointflow-fitter", "-c", cfg)
    fitter2.summary("params", 30, joint="knee", version=1)
    check(gateway.wait_exit(60) == 0, "gateway failed")
    check(fusion.wait_exit(30) == 0, "fusion failed")
    fitter2.stop()
    rows = read_angles(run.path("angles.csv"))[1:]
    check(len(rows) == 6000, f"expected 6000 angles, got {len(rows)}")
    status = [r[5] for r in rows]
    first_stale = status.index("stale") if "stale" in status else -1
    check(first_stale > 0, "fusion never marked its angles stale while the fitter was down")
    check(all(r[1] != "nan" for r in rows[first_stale:]), "angles stopped flowing while the fitter was down")
    v_before = int(rows[first_stale][4])
    after = [i for i in range(first_stale, len(rows)) if status[i] == "tracking" and int(rows[i][4]) > v_before]
    check(after, "fusion never adopted the restarted fitter's parameters")
    check(all(status[i] != "stale" for i in range(after[0], len(rows))), "still stale after adopting new parameters")
    # Parameters from the first fitter's session, then from the restarted fitter's (a new session).
    sessions = received_sessions(fusion, "knee")
    check(len(sessions) == 2, f"expected parameters from 2 fitter sessions, one after the other: {sessions}")
    err = versions_change_only_at_boundaries([[]] + rows)
    check(err is None, err)
    print(f"stale from sample {first_stale}, restarted fitter's parameters from sample {after[0]} "
          f"(version {rows[after[0]][4]}); fitter down for 3 s")


def t_fitter_killed_repeatedly(run):
    # 4 x 500 Hz: the fitter's SHM listener is busy often enough that some SIGKILL finds it
    # processing, not waiting, which the writers' watchdog cannot tell from a live listener.
    # Without the fix, 10 of 15 restarts (all after the first failure) received nothing.
    cfg = run.config("LIVE", gateway="source: SOURCE_SIM rate: 4 sim { duration_s: 600 rate_hz: 500 }")
    fitter = run.start("fitter0", "jointflow-fitter", "-c", cfg)
    fitter.wait_log("ready")
    gateway = run.start("gateway", "jointflow-gateway", "-c", cfg, "--wait-readers", "1")
    fitter.summary("params", 30, joint="knee", version=1)
    run.killed = True
    waits = []
    for i in range(1, 9):
        time.sleep(0.5)
        fitter.kill()
        time.sleep(0.5)
        fitter = run.start(f"fitter{i}", "jointflow-fitter", "-c", cfg)
        t0 = time.time()
        # First parameters: 0.5-3.5 s after the start (both transports, 2-core machine, load ~5); 10 s.
        fitter.summary("params", 10, joint="knee", version=1)
        waits.append(time.time() - t0)
    check(gateway.p.poll() is None, f"gateway exited ({gateway.p.returncode}) before the end")
    check(gateway.stop(30) == 0, "gateway did not stop cleanly")
    check(fitter.stop() == 0, "last fitter did not stop cleanly")
    print("first parameters after each restart: " + ", ".join(f"{w:.1f}" for w in waits) + " s")


TESTS = {
    "fitter_killed": (t_fitter_killed, 44),
    "fitter_killed_repeatedly": (t_fitter_killed_repeatedly, 223),
}

if __name__ == "__main__":
    sys.exit(main(TESTS))
