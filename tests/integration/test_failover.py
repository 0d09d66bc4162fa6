#!/usr/bin/env python3
"""Fitter fail-over (issue 9, section 4): two fitters for the same joint with live.fitter_failover
(DDS exclusive ownership on jointflow/params, strengths 10 and 5, AUTOMATIC writer liveliness of
live.fitter_lease_ms). Only the stronger one's parameters reach the fusion; after `kill -9` of it
the fusion's reader notices the lost liveliness within the lease, the standby writes its latest
parameters again at that moment (services/fitter/takeover_republish.hpp), and the fusion adopts
them at its first boundary after the detection. Versions never go back, the angles are never
stale for more than one boundary.
    test_failover.py kill_primary
Env: JF_BIN_DIR, JF_SOURCE_DIR; JF_KILL_PHASE_MS (optional): kill this long into the boundary
instead of at a random point of it."""
import datetime
import math
import os
import random
import re
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from harness import (check, main, read_angles, received_sessions, summary_lines,  # noqa: E402
                     versions_change_only_at_boundaries)

RATE_HZ = 100
CHECK_EVERY = 25          # core default: one boundary = 25 samples = 250 ms at 100 Hz
LEASE_MS = 50             # live.fitter_lease_ms default (kDefaultFitterLeaseMs)
CONFIRM_MS = 25           # TakeoverRepublishParams::confirm_ns: the standby's second write
HOLD_MS = 35              # TakeoverWaitParams::hold_ns: how long the fusion's boundary may wait for it
# Bounds, near the 12 runs quoted in deploy/README.md ("Fitter fail-over"; 2-core machine, load
# 1-11): the fusion logged the loss 42-58 ms after the kill (the lease, less up to one assertion
# period of lease/4, plus the fusion's poll of at most 10 ms), then adopted at the first
# boundary after it (20-240 ms of stream later; twice, 10 ms before a boundary, at the next),
# 51-299 ms after the kill. Margins: 22 ms over the slowest detection seen (timers on a loaded
# host); the delay bound is that plus one boundary plus 20 ms (51 ms over the slowest seen).
DETECT_MAX_MS = LEASE_MS + 30
DELAY_MAX_MS = DETECT_MAX_MS + 250 + 20   # + at most one boundary to the first one after it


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
    primary.summary("params", 60, joint="knee", version=2)
    secondary.summary("params", 60, joint="knee", version=2)
    # The kill falls anywhere in a boundary (the delay to the next boundary is part of the result).
    # JF_KILL_PHASE_MS fixes it (to reproduce a case: the primary's version 2 is logged just after
    # a boundary, so about 190 ms puts the fusion's detection some 10 ms before the next one).
    phase_env = os.environ.get("JF_KILL_PHASE_MS")
    phase_s = float(phase_env) / 1000.0 if phase_env else random.uniform(0.0, CHECK_EVERY / RATE_HZ)
    time.sleep(2.0 + phase_s)
    # The fusion logs each change of the session it receives. Before the kill the primary must
    # own the joint (the secondary may come first while the primary is still being matched).
    received = received_sessions(fusion, "knee")
    check(received and received[-1] == sess_p, f"before the kill the fusion received sessions {received}; "
                                               f"the last must be the primary's {sess_p} (exclusive ownership)")
    switches_before = len(received) - 1
    # Losses of a live fitter's liveliness (an overloaded host) before the kill: reported, not
    # failed on (they hand the joint to the standby until the primary's next boundary).
    false_losses = fusion.text().count("[fitter-lost]")
    run.killed = True
    t_kill = time.time()  # before the kill: the delays below are upper bounds
    primary.kill()
    day = datetime.datetime.now().replace(hour=0, minute=0, second=0, microsecond=0)

    def first_after_kill(pattern, what, timeout=10.0):
        rx = re.compile(pattern)
        end = time.time() + timeout
        while time.time() < end:
            for line in fusion.text().splitlines():
                mm = rx.match(line)
                if mm and log_time(line, day) >= t_kill - 0.001:
                    return mm, log_time(line, day)
            time.sleep(0.05)
        check(False, f"the fusion did not log {what} within {timeout:.0f} s of the kill")

    lost, t_lost = first_after_kill(r".*\[fitter-lost\] .* at sample knee=(\d+):", "the primary's lost liveliness")
    m, t_adopt = first_after_kill(r".*adopting parameters of a new fitter session \(version (\d+)\) at sample (\d+)",
                                  "the adoption of the secondary's parameters")
    detect_ms = (t_lost - t_kill) * 1000.0
    delay_ms = (t_adopt - t_kill) * 1000.0
    check(gateway.wait_exit(90) == 0, "gateway failed")
    check(fusion.wait_exit(30) == 0, "fusion failed")
    check(secondary.stop() == 0, "secondary fitter did not stop cleanly")
    received = received_sessions(fusion, "knee")
    check(received[-2:] == [sess_p, sess_s], f"sessions received: {received}; "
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
    # The first boundary after the detection: the output index b >= n (outputs 0..n-1 were out
    # when the loss was logged) with (b + 1) % CHECK_EVERY == 0; the adoption names sample b + 1.
    n, adopted_at = int(lost.group(1)), int(m.group(2))
    first = math.ceil((n + 1) / CHECK_EVERY) * CHECK_EVERY
    to_first_ms = (first - n) * 1000.0 / RATE_HZ  # stream time from the detection to that boundary
    rewrites = [d["boundary"] for d in summary_lines(secondary.text(), "takeover") if d.get("joint") == "knee"]
    # Which of the standby's samples the fusion took first (one it wrote again, or its next boundary).
    got = [d["boundary"] for d in summary_lines(fusion.text(), "received")
           if d.get("joint") == "knee" and d.get("session") == sess_s]
    took = got[-1] if got else "none"
    holds = re.findall(r"\[takeover-wait\] joint=knee boundary at sample (\d+) held ([0-9.]+) ms for the next "
                       r"owner's parameters: (received|none came)", fusion.text())
    standby_lines = [ln for ln in secondary.text().splitlines() if "another fitter's parameters writer lost" in ln]
    standby_ms = (log_time(standby_lines[0], day) - t_kill) * 1000.0 if standby_lines else float("nan")
    print(f"kill -9 of the primary (2 s + {phase_s * 1000:.0f} ms after its version 2): lost liveliness seen by the fusion "
          f"after {detect_ms:.0f} ms (sample {n}), by the standby after {standby_ms:.0f} ms; "
          f"secondary's parameters adopted after {delay_ms:.0f} ms (version {m.group(1)} at sample {adopted_at}; "
          f"first boundary after the detection: {first}, {to_first_ms:.0f} ms on); lease {LEASE_MS} ms, boundary "
          f"{boundary_ms:.0f} ms; the standby wrote its latest parameters again (boundaries {rewrites}), the fusion "
          f"took its boundary {took} first; boundary held for it: {holds or 'no'}; longest stale run "
          f"{longest} samples; {switches_before} owner switch(es) and {false_losses} lost liveliness before the kill")
    check(len(rewrites) >= 1, "the standby did not write its latest parameters again at the takeover")
    check(detect_ms <= DETECT_MAX_MS, f"the fusion saw the primary's lost liveliness {detect_ms:.0f} ms after the "
                                      f"kill (bound {DETECT_MAX_MS} ms)")
    # Always at the first boundary after the detection: one that comes before the standby's write
    # waits for it (up to HOLD_MS, services/fusion/takeover_wait.hpp).
    check(adopted_at == first,
          f"adopted at sample {adopted_at}; the first boundary after the detection (sample {n}) is {first}")
    # A hold elsewhere (a live fitter missing its lease on a loaded host) is only reported.
    held_here = [h for h in holds if int(h[0]) == adopted_at]
    check(all(h[2] == "received" and float(h[1]) <= HOLD_MS + 5 for h in held_here),
          f"the boundary held for the standby's parameters did not get them in time: {held_here}")
    check(delay_ms <= DELAY_MAX_MS, f"adopted {delay_ms:.0f} ms after the kill (bound {DELAY_MAX_MS} ms)")


TESTS = {
    "kill_primary": (t_kill_primary, 126),
}

if __name__ == "__main__":
    sys.exit(main(TESTS))
