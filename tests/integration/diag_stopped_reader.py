#!/usr/bin/env python3
"""Diagnosis, not a ctest: does a stopped fusion hold up another one? (the open SHM question of
integration.fusion_throttled, docs/ARCHITECTURE.md "Overload"). The pipeline of test_overload.py
(gateway at 1 kHz per sensor, fitter, fusions A and B, on fusion_throttled's domain: run it under
/work/iso) runs for 400 s; A is stopped for 400 ms every 500 ms. Whenever B's angle CSV
gets no row for HOLD_MS while A is stopped, it prints A's and the gateway's thread stacks (gdb),
taken before A is continued, and counts the event.
    JF_IT_TRANSPORT=shm|udp /work/iso python3 diag_stopped_reader.py [CYCLES [HOLD_MS]]
CYCLES: stops (default 500, ~5 min), HOLD_MS: B's silence that counts (default 100 ms).
Env: JF_BIN_DIR, JF_SOURCE_DIR (as the tests)."""
import os
import signal
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import harness  # noqa: E402
from test_overload import CsvTail  # noqa: E402


def main():
    if any(a in ("-h", "--help") for a in sys.argv[1:]):
        print(__doc__)
        return 0
    cycles = int(sys.argv[1]) if len(sys.argv) > 1 else 500
    hold_s = (float(sys.argv[2]) if len(sys.argv) > 2 else 100.0) / 1000.0
    run = harness.Run("diag-stopped-reader", harness.transport_domain(167))
    cfg = run.config("LIVE", gateway="source: SOURCE_SIM rate: 1 sim { duration_s: 400 rate_hz: 1000 }",
                     dds_extra="live_imu_depth: 256")
    fitter = run.start("fitter", "jointflow-fitter", "-c", cfg)
    fa = run.start("fusion_a", "jointflow-fusion", "-c", cfg, "--exit-at-end", "--angles-out", run.path("a.csv"))
    fb = run.start("fusion_b", "jointflow-fusion", "-c", cfg, "--exit-at-end", "--angles-out", run.path("b.csv"))
    for p in (fitter, fa, fb):
        p.wait_log("ready")
    tb = CsvTail(run.path("b.csv"))
    tb.start()
    gw = run.start("gateway", "jointflow-gateway", "-c", cfg, "--wait-readers", "3")
    while len(tb.rows) < 5000:  # 5 s of angles: fitted, and past start-up
        time.sleep(0.01)
    events, done = 0, 0
    try:
        for c in range(cycles):
            if gw.p.poll() is not None:
                break
            fa.p.send_signal(signal.SIGSTOP)
            s = time.monotonic()
            held = False
            while not held and time.monotonic() - s < 0.4:
                last = tb.rows[-1][0] if tb.rows else 0.0
                held = time.monotonic() - last > hold_s and last > s - 0.05
                time.sleep(0.005)
            if held:
                events += 1
                print(f"stop {c}: fusion B got no row for {hold_s * 1000:.0f} ms while A was stopped", flush=True)
                print("== fusion A (stopped) ==", harness.thread_stacks(fa.p.pid), flush=True)
                print("== gateway ==", harness.thread_stacks(gw.p.pid), flush=True)
            while time.monotonic() - s < 0.4:
                time.sleep(0.005)
            fa.p.send_signal(signal.SIGCONT)
            done += 1
            time.sleep(0.1)
    finally:
        fa.p.send_signal(signal.SIGCONT)
        for p in run.procs:
            p.kill()
        run.killed = True
        run.finish(True)
    print(f"transport {harness.TRANSPORT}: {events} holds of fusion B >= {hold_s * 1000:.0f} ms in {done} stops of fusion A")
    return 0


if __name__ == "__main__":
    sys.exit(main())
