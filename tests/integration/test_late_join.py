#!/usr/bin/env python3
"""A fusion started after the fitter finished gets the last parameters at once (jointflow/params is
TRANSIENT_LOCAL, KEEP_LAST 1 per joint). One test per ctest entry: test_late_join.py <test>.
late_fusion: the version the late fusion receives equals the fitter's last_version ([end-of-stream]).
Env: JF_BIN_DIR (built executables), JF_SOURCE_DIR (repo). DDS domain 45."""
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from harness import check, main  # noqa: E402


def t_late_fusion(run):
    # Gateway + fitter run a short simulation to its end; a fusion started afterwards must get
    # the last parameters at once (TRANSIENT_LOCAL, KEEP_LAST 1 per joint).
    cfg = run.config("LIVE", gateway="source: SOURCE_SIM rate: 10 sim { duration_s: 30 rate_hz: 100 }")
    fitter = run.start("fitter", "jointflow-fitter", "-c", cfg)
    fitter.wait_log("ready")
    gateway = run.start("gateway", "jointflow-gateway", "-c", cfg, "--wait-readers", "1")
    check(gateway.wait_exit(60) == 0, "gateway failed")
    last = fitter.summary("end-of-stream", 20, joint="knee")["last_version"]
    t0 = time.time()
    fusion = run.start("fusion", "jointflow-fusion", "-c", cfg)
    got = fusion.summary("received", 10, joint="knee", has_params=1)["version"]
    dt = time.time() - t0
    check(got == last, f"late fusion got version {got}, the fitter's last is {last}")
    check(dt < 5.0, f"late fusion needed {dt:.1f} s")
    print(f"late fusion received version {last} {dt:.2f} s after start")
    fusion.stop()
    fitter.stop()


TESTS = {
    "late_fusion": (t_late_fusion, 45),
}

if __name__ == "__main__":
    sys.exit(main(TESTS))
