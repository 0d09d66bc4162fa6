#!/usr/bin/env python3
"""Shutdown under repair traffic: 8 sensors x 1 kHz replayed as fast as possible into a fitter and a
fusion kept slow (SIGSTOP/SIGCONT), so the gateway's reliable writer holds thousands of
unacknowledged samples at its end. One test per ctest entry: test_replay_shutdown.py <test>.
fast_replay_shutdown: the gateway exits 0 within 20 s after its last sample; fitter and fusion
  exit 0 on SIGINT within 20 s.
Env: JF_BIN_DIR (built executables), JF_SOURCE_DIR (repo). DDS domain 48."""
import os
import signal
import subprocess
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from harness import BIN, check, main  # noqa: E402


def t_fast_replay_shutdown(run):
    # Live mode, 8 sensors x 1 kHz replayed as fast as possible into a fitter and a fusion that are
    # kept slow by pausing them (SIGSTOP 40 ms / SIGCONT 20 ms): they stay matched, fall far behind
    # and keep asking for repairs, so the gateway's reliable writer still holds thousands of
    # unacknowledged samples when its stream ends. It must still exit promptly and cleanly (this
    # once took minutes: see DdsNode::~DdsNode), and the readers must stop cleanly afterwards.
    # (The first version overloaded the CPU instead; under that load Fast DDS 2.9 once aborted the
    # fitter on an internal assertion in PDP::check_remote_participant_liveliness, a race in the
    # library. Readers that are merely stopped do not reproduce the hang: the repair traffic does.)
    sim_csv = run.path("sim.csv")
    r = subprocess.run([os.path.join(BIN, "jointflow-sim"), "--out", sim_csv, "--duration", "10", "--rate", "1000"],
                       capture_output=True, text=True, timeout=120)
    check(r.returncode == 0, f"jointflow-sim failed: {r.stderr}")
    sensors = [f"{k}{j}" for j in range(4) for k in ("p", "d")]
    joints = [(f"j{j}", f"p{j}", f"d{j}") for j in range(4)]
    gw = "rate: 0 " + " ".join(f'csv {{ path: "{sim_csv}" t_sensor: "p{j}" s_sensor: "d{j}" }}' for j in range(4))
    cfg = run.config("LIVE", sensors=sensors, joints=joints, gateway="source: SOURCE_CSV " + gw)
    fitter = run.start("fitter", "jointflow-fitter", "-c", cfg)
    fusion = run.start("fusion", "jointflow-fusion", "-c", cfg)
    fitter.wait_log("ready")
    fusion.wait_log("ready")
    gateway = run.start("gateway", "jointflow-gateway", "-c", cfg, "--wait-readers", "2", "--log-level", "info")
    gateway.wait_log(r"replaying 10000 rows", 30)
    done = threading.Event()

    def throttle():
        while not done.is_set():
            for p in (fitter, fusion):
                p.p.send_signal(signal.SIGSTOP)
            done.wait(0.04)
            for p in (fitter, fusion):
                p.p.send_signal(signal.SIGCONT)
            done.wait(0.02)

    th = threading.Thread(target=throttle, daemon=True)
    th.start()
    try:
        gateway.wait_log(r"published 80000 samples", 90)
        gateway.wait_log("shutting down", 30)
        t0 = time.time()
        check(gateway.wait_exit(20) == 0, "gateway failed")
        dt_gw = time.time() - t0
    finally:
        done.set()
        th.join()
        for p in (fitter, fusion):
            p.p.send_signal(signal.SIGCONT)
    t1 = time.time()
    check(fitter.stop(20) == 0 and fusion.stop(20) == 0, "fitter/fusion did not stop cleanly on SIGINT")
    print(f"gateway exited {dt_gw:.2f} s after 'shutting down' with its readers throttled; "
          f"fitter+fusion stopped in {time.time() - t1:.2f} s")


TESTS = {
    "fast_replay_shutdown": (t_fast_replay_shutdown, 48),
}

if __name__ == "__main__":
    sys.exit(main(TESTS))
