#!/usr/bin/env python3
"""Fitter fail-over (issue 9, section 4): two fitters for the same joint with live.fitter_failover
(DDS exclusive ownership on jointflow/params, strengths 10 and 5). Only the stronger one's
parameters reach the fusion; after `kill -9` of it the fusion adopts the other's within its
liveliness lease plus one boundary, versions never go back and the angles are never stale.
    test_failover.py kill_primary
Env: JF_BIN_DIR, JF_SOURCE_DIR."""
import datetime
import os
import re
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from harness import check, main, read_angles, versions_change_only_at_boundaries  # noqa: E402

RATE_HZ = 100
CHECK_EVERY = 25          # core default: one boundary = 25 samples = 250 ms at 100 Hz
LEASE_MS = 200           # live.fitter_lease_ms default


def log_time(line, day):
    """Wall time of a harness log line '[HH:MM:SS.mmm] ...' (spdlog, local time)."""
    m = re.match(r"\[(\d\d):(\d\d):(\d\d)\.(\d\d\d)\]", line)
    t = day.replace(hour=int(m.group(1)), minute=int(m.group(2)), second=int(m.group(3)),
                    microsecond=int(m.group(4)) * 1000)
    return t.timestamp()


def t_kill_primary(run):
    cfg = run.config("LIVE", gateway=f"source: SOURCE_SIM rate: 1 sim {{ duration_s: 40 rate_hz: {RATE_HZ} }}",
                     extra="live { fitter_failover: true }\n")
    primary = run.start("primary", "jointflow-fitter", "-c", cfg, "--strength", "10")
    secondary = run.start("secondary", "jointflow-fitter", "-c", cfg, "--strength", "5")
    fusion = run.start("fusion", "jointflow-fusion", "-c", cfg, "--exit-at-end", "--angles-out", run.path("angles.csv"))
    sess_p = primary.wait_log(r"session ([0-9a-f]{16})").group(1)
    sess_s = secondary.wait_log(r"session ([0-9a-f]{16})").group(1)
    fusion.wait_log("ready")
    gateway = run.start("gateway", "jointflow-gateway", "-c", cfg, "--wait-readers", "3")
    primary.wait_log(r"\[params\] joint=knee version=2", 60)
    secondary.wait_log(r"\[params\] joint=knee version=2", 60)
    time.sleep(2.0)
    # The fusion logs each change of the session it receives. Before the kill the primary must
    # own the joint (the secondary may come first while the primary is still being matched).
    received = re.findall(r"\[received\] joint=knee session=([0-9a-f]{16})", fusion.text())
    check(received and received[-1] == sess_p, f"before the kill the fusion received sessions {received}; "
                                               f"the last must be the primary's {sess_p} (exclusive ownership)")
    switches_before = len(received) - 1
    run.killed = True
    primary.kill()
    t_kill = time.time()
    day = datetime.datetime.now().replace(hour=0, minute=0, second=0, microsecond=0)
    rx = re.compile(r".*adopting parameters of a new fitter session \(version (\d+)\) at sample (\d+)")
    m = None
    end = time.time() + 10
    while m is None and time.time() < end:
        for line in fusion.text().splitlines():
            mm = rx.match(line)
            if mm and log_time(line, day) > t_kill:
                m = mm
                break
        time.sleep(0.05)
    check(m is not None, "the fusion did not adopt the secondary's parameters within 10 s of the kill")
    delay_ms = (log_time(m.group(0), day) - t_kill) * 1000.0
    check(gateway.wait_exit(90) == 0, "gateway failed")
    check(fusion.wait_exit(30) == 0, "fusion failed")
    check(secondary.stop() == 0, "secondary fitter did not stop cleanly")
    received = re.findall(r"\[received\] joint=knee session=([0-9a-f]{16})", fusion.text())
    check(received[-1] == sess_s and received[-2] == sess_p, f"sessions received: {received}; "
                                                             "expected the primary's, then the secondary's")
    rows = read_angles(run.path("angles.csv"))[1:]
    check(len(rows) == 40 * RATE_HZ, f"expected {40 * RATE_HZ} angles, got {len(rows)}")
    versions = [int(r[4]) for r in rows]
    check(all(b >= a for a, b in zip(versions, versions[1:])), "params_version went back")
    err = versions_change_only_at_boundaries([[]] + rows)
    check(err is None, err)
    longest, cur = 0, 0
    for r in rows:
        cur = cur + 1 if r[5] == "stale" else 0
        longest = max(longest, cur)
    check(longest <= CHECK_EVERY, f"stale for {longest} samples in a row (more than one boundary)")
    boundary_ms = 1000.0 * CHECK_EVERY / RATE_HZ
    print(f"secondary's parameters adopted {delay_ms:.0f} ms after kill -9 of the primary "
          f"(lease {LEASE_MS} ms, boundary {boundary_ms:.0f} ms), version {m.group(1)} at sample "
          f"{m.group(2)}; longest stale run {longest} samples; {switches_before} owner switch(es) before the kill")
    # The owner changes when the lease runs out; the secondary's next boundary is then adopted at
    # the fusion's next boundary: lease + 1 boundary (+ 100 ms for scheduling on a loaded machine).
    check(delay_ms <= LEASE_MS + boundary_ms + 100, f"adopted {delay_ms:.0f} ms after the kill")


TESTS = {
    "kill_primary": (t_kill_primary, 126),
}

if __name__ == "__main__":
    sys.exit(main(TESTS))
