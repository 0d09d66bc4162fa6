#!/usr/bin/env python3
"""Overload and recovery of the live RELIABLE IMU path (issue 12, item 3): a consumer that cannot
keep up loses a bounded, counted share of the IMU frames, the other consumers lose nothing, and
once the overload ends it is back to zero loss and real-time latency within a bound.
    test_overload.py fusion_stalled | fusion_throttled
A live simulated stream at 1 kHz per sensor (1 joint, 2 sensors, one IMU frame per tick) feeds
the fitter and two fusions, A and B. Only A is overloaded, with signals, which is deterministic on
a shared machine: while stopped it can take nothing, so it is at any multiple of its capacity.
fusion_stalled: A is stopped (SIGSTOP) for 2 s, 8 times its IMU history (dds.live_imu_depth,
  256 frames), then continued (SIGCONT).
fusion_throttled: for 3 s A runs 100 ms of every 500 ms (stopped 400 ms: more than its history),
  so it falls behind, asks for repairs and catches up six times in a row.
Both tests tail the two fusions' angle CSVs, stamping every row with the wall clock when it
appears, and check:
  - every reader accounts for every published sample: published = 2 x angles + unpaired +
    invalid + missing (fusion A, fusion B, fitter; as integration.lossy_best_effort);
  - A's loss is bounded: at most what was published while it was stopped; and A was overloaded
    (each stop shows in its rows after the SIGCONT as lateness or as a gap, together >= 80 % of it);
  - B, never stopped, keeps its angles coming, gap-free and on time, from A's first stop to
    AFTER_S after its last SIGCONT: a stalled reader costs the others nothing;
  - throttled: A's angles keep coming in every slot it runs, at most a stop plus LATE_MS late;
  - after the last SIGCONT, A is back (CAUGHT_UP_S of gap-free rows within REALTIME_MS) within
    RECOVERY_S, and then loses nothing and stays within LATE_MS for AFTER_S.
Lateness: the wall time at which a row appears in the CSV (polled every 5 ms; the fusion flushes
once per pass) minus its stream time t, relative to the smallest such value of the same CSV
before the overload (the gateway replays at real time, so that value is a constant plus the
pipeline's best latency). Env: JF_BIN_DIR (built executables), JF_SOURCE_DIR (repo). DDS domains
166-167."""
import os
import re
import signal
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from harness import check, main  # noqa: E402

RATE_HZ = 1000       # per sensor; frames (one per tick) at the same rate
DEPTH = 256          # dds.live_imu_depth (the default), frames
OVERLOAD_AT_S = 5.0  # stream time of A's first stop (after the fitter's first fits)
# Measured 2026-12-16 on the 2-core machine shared with three other engineers' builds and tests
# (load average 9-12), 23 runs over both tests and transports (12 with these exact bounds):
# - fusion B's latest row while A was overloaded (to AFTER_S after): 12-165 ms; over a whole run
#   up to 333 ms (outside the overload, when the machine itself held B back);
# - recovery after the last SIGCONT: 0.010-0.159 s;
# - with dds.live_imu_depth 2000 (the live depth before issue 12) fusion_stalled recovered in
#   0.555-0.673 s (3 runs, both transports) and fails on RECOVERY_S.
# Real time, for the recovery: a row at most this much later than the fastest row before the
# overload (B's p99 over a run was 10-60 ms, 97-254 ms in the busiest runs).
REALTIME_MS = 100.0
# Recovered = CAUGHT_UP_S of gap-free rows within REALTIME_MS; it must start within RECOVERY_S of
# the last SIGCONT: about twice the slowest recovery measured, under a third of issue 12's 1 s.
RECOVERY_S = 0.3
CAUGHT_UP_S = 1.0
# After the recovery, and for B during the overload: nothing lost and no row later than LATE_MS
# for AFTER_S (1.8 x B's latest row measured while A was overloaded).
AFTER_S = 2.0
LATE_MS = 300.0


class CsvTail(threading.Thread):
    """Reads a growing angle CSV and stamps each new row with time.monotonic() when it was seen."""

    def __init__(self, path):
        super().__init__(daemon=True)
        self.path, self.rows, self.stop = path, [], threading.Event()

    def run(self):
        while not os.path.exists(self.path) and not self.stop.is_set():
            time.sleep(0.005)
        with open(self.path) as f:
            buf = ""
            while True:
                chunk = f.read()
                now = time.monotonic()
                if chunk:
                    buf += chunk
                    *lines, buf = buf.split("\n")
                    for ln in lines:
                        c = ln.split(",")
                        if c[0] == "t":  # the header (the file exists before it is flushed)
                            continue
                        if not c[5].startswith("sensor_lost"):  # status rows are not angles
                            self.rows.append((now, float(c[0])))
                elif self.stop.is_set():
                    return
                else:
                    time.sleep(0.005)


def end_counts(proc, what):
    c = proc.summary("end-of-stream", 30, joint="knee")
    return dict(angles=c["angles"], unpaired=c["unpaired"], invalid=c["invalid"], missing=c["missing"], what=what)


def lateness_ms(rows, before):
    """Each row's lateness, relative to the fastest row seen before `before` (monotonic)."""
    base = min(seen - t for seen, t in rows if seen < before)
    return [1000.0 * (seen - t - base) for seen, t in rows]


def gap_after(rows, i):
    return i > 0 and rows[i][1] - rows[i - 1][1] > 1.5 / RATE_HZ


def overloaded_pipeline(run, duration_s, overload):
    """Gateway, fitter and fusions A and B; calls overload(fusion_a) once A's rows reach
    OVERLOAD_AT_S; it returns A's stopped intervals [(stop, cont)] (monotonic)."""
    cfg = run.config("LIVE", gateway=f"source: SOURCE_SIM rate: 1 sim {{ duration_s: {duration_s} rate_hz: {RATE_HZ} }}",
                     dds_extra=f"live_imu_depth: {DEPTH}")
    fitter = run.start("fitter", "jointflow-fitter", "-c", cfg)
    fa = run.start("fusion_a", "jointflow-fusion", "-c", cfg, "--exit-at-end", "--angles-out", run.path("a.csv"))
    fb = run.start("fusion_b", "jointflow-fusion", "-c", cfg, "--exit-at-end", "--angles-out", run.path("b.csv"))
    for p in (fitter, fa, fb):
        p.wait_log("ready")
    ta, tb = CsvTail(run.path("a.csv")), CsvTail(run.path("b.csv"))
    ta.start()
    tb.start()
    gateway = run.start("gateway", "jointflow-gateway", "-c", cfg, "--wait-readers", "3")
    end = time.monotonic() + 60
    while not (ta.rows and ta.rows[-1][1] >= OVERLOAD_AT_S):
        check(time.monotonic() < end and gateway.p.poll() is None, f"fusion A did not reach t = {OVERLOAD_AT_S} s")
        time.sleep(0.005)
    try:
        stops = overload(fa)
    finally:
        fa.p.send_signal(signal.SIGCONT)  # never leave it stopped (the harness stops it with SIGINT)
    check(gateway.wait_exit(60) == 0, "gateway failed")
    a, b = end_counts(fa, "fusion A"), end_counts(fb, "fusion B")
    check(fa.wait_exit(30) == 0 and fb.wait_exit(30) == 0, "a fusion did not exit cleanly")
    f = fitter.summary("end-of-stream", 30, joint="knee")
    fit = dict(angles=f["samples"], unpaired=f["unpaired"], invalid=0, missing=f["missing"], what="fitter")
    check(fitter.stop(20) == 0, "fitter did not stop cleanly")
    for t in (ta, tb):
        t.stop.set()
        t.join(5)
    g = gateway.summary("replay-stats")
    check(g["write_failures"] == 0, f"gateway: {g}")
    published = g["samples"]
    check(published == 2 * RATE_HZ * duration_s, f"gateway published {published}, expected {2 * RATE_HZ * duration_s}")

    # Every sample accounted for, by every reader.
    for c in (a, b, fit):
        total = 2 * c["angles"] + c["unpaired"] + c["invalid"] + c["missing"]
        check(total == published, f"{c['what']}: 2 x {c['angles']} angles + {c['unpaired']} unpaired + "
                                  f"{c['invalid']} invalid + {c['missing']} missing = {total} != {published} published")
    check(len(ta.rows) == a["angles"] and len(tb.rows) == b["angles"],
          f"CSV rows {len(ta.rows)} / {len(tb.rows)} != angles {a['angles']} / {b['angles']}")

    # A's loss is bounded by what was published while it could take nothing.
    stopped_s = sum(c - s for s, c in stops)
    check(a["missing"] <= 2 * RATE_HZ * stopped_s * 1.05,
          f"fusion A: {a['missing']} missing, more than the {2 * RATE_HZ * stopped_s:.0f} samples published while "
          f"it was stopped ({stopped_s:.2f} s)")
    # B never stopped: from A's first stop to AFTER_S after its last SIGCONT, B's rows keep coming,
    # gap-free (nothing lost) and on time. Outside that span the machine's own hiccups may cost B
    # samples too (a reader kept from running for more than its 256-frame history loses; seen once
    # on a machine with load average 10); that is not what is tested here.
    t_first, t_last = stops[0][0], stops[-1][1]
    late_b = lateness_ms(tb.rows, t_first)
    window_b = [i for i, (seen, _) in enumerate(tb.rows) if t_first <= seen <= t_last + AFTER_S]
    bad = [i for i in window_b if gap_after(tb.rows, i)]
    check(not bad, f"fusion B lost samples while A was overloaded: gaps before rows {bad[:5]}")
    during_b = sum(1 for seen, _ in tb.rows if t_first <= seen <= t_last)
    check(during_b >= 0.9 * RATE_HZ * (t_last - t_first), f"fusion B: only {during_b} angles during A's overload")
    worst_b = max(late_b[i] for i in window_b)
    check(worst_b <= LATE_MS, f"fusion B: a row {worst_b:.0f} ms late while A was overloaded (bound {LATE_MS} ms)")

    # A was overloaded: the span of each stop shows in the rows it took right after the SIGCONT,
    # as lateness (a backlog delivered) or as a gap in stream time (frames dropped), or both.
    rows = ta.rows
    late_a = lateness_ms(rows, t_first)
    for s, c in stops:
        idx = [i for i, (seen, _) in enumerate(rows) if c <= seen <= c + 0.1]
        check(idx and idx[0] > 0, f"fusion A: no rows after its SIGCONT at +{c - t_first:.2f} s")
        held = max(late_a[i] for i in idx) + max(1000.0 * (rows[i][1] - rows[i - 1][1]) for i in idx)
        check(held >= 800.0 * (c - s), f"fusion A: the rows after SIGCONT at +{c - t_first:.2f} s show "
                                       f"{held:.0f} ms of lateness + gap, less than its {c - s:.2f} s stop")
    # After the last SIGCONT: the first row from which A's rows are gap-free and on time for
    # CAUGHT_UP_S of stream: the recovery. From there for AFTER_S: no gap at all (zero loss), and
    # no row later than LATE_MS (as for B: the machine's scheduling, not the overload).
    first_after = next(i for i, r in enumerate(rows) if r[0] > t_last)
    span = int(CAUGHT_UP_S * RATE_HZ)
    rec, run_len = None, 0
    for i in range(first_after, len(rows)):
        run_len = run_len + 1 if late_a[i] <= REALTIME_MS and not gap_after(rows, i) else 0
        if run_len >= span:
            rec = i - span + 1
            break
    check(rec is not None, "fusion A never got back to gap-free real-time angles for "
                           f"{CAUGHT_UP_S} s after the last SIGCONT")
    recovery = rows[rec][0] - t_last
    normal = [i for i in range(rec, len(rows)) if rows[i][0] <= rows[rec][0] + AFTER_S]
    gaps_later = [i for i in normal[1:] if gap_after(rows, i)]
    before = [l for (seen, _), l in zip(rows, late_a) if seen < t_first]
    p99 = sorted(late_b)[int(0.99 * (len(late_b) - 1))]
    print(f"published {published}; fusion A: {a['angles']} angles, {a['missing']} missing ({stopped_s:.2f} s stopped), "
          f"{a['unpaired']} unpaired; fusion B: {b['angles']} angles, {b['missing']} missing, rows late p99 "
          f"{p99:.1f} ms, max {worst_b:.1f} ms during the overload, {max(late_b):.1f} ms in all; fitter: "
          f"{fit['missing']} missing")
    print(f"fusion A: latest row {max(before):.1f} ms before the overload, {max(late_a[first_after:]):.0f} ms after the "
          f"last SIGCONT, {max(late_a[i] for i in normal):.1f} ms in the {AFTER_S} s after its recovery; gap-free and within {REALTIME_MS:.0f} ms "
          f"from {recovery:.3f} s after the last SIGCONT (row t = {rows[rec][1]:.3f} s; {len(rows) - rec} rows after)")
    check(recovery <= RECOVERY_S, f"fusion A took {recovery:.3f} s after the last SIGCONT to be back to gap-free "
                                  f"real-time angles (bound {RECOVERY_S} s)")
    check(not gaps_later, f"fusion A lost samples in the {AFTER_S} s after its recovery: gaps before rows "
                          f"{gaps_later[:5]}")
    check(len(normal) >= 0.9 * RATE_HZ * AFTER_S, f"fusion A: only {len(normal)} rows in the {AFTER_S} s after its recovery")
    worst = max(late_a[i] for i in normal)
    check(worst <= LATE_MS, f"fusion A: a row {worst:.0f} ms late after its recovery (bound {LATE_MS} ms)")
    return rows, late_a, stops


def t_fusion_stalled(run):
    def stall(fa):
        fa.p.send_signal(signal.SIGSTOP)
        s = time.monotonic()
        time.sleep(2.0)
        fa.p.send_signal(signal.SIGCONT)
        return [(s, time.monotonic())]

    overloaded_pipeline(run, 14, stall)


STOP_MS, RUN_MS, CYCLES = 400, 100, 6


def t_fusion_throttled(run):
    def throttle(fa):
        stops = []
        for _ in range(CYCLES):
            fa.p.send_signal(signal.SIGSTOP)
            s = time.monotonic()
            time.sleep(STOP_MS / 1000.0)
            fa.p.send_signal(signal.SIGCONT)
            stops.append((s, time.monotonic()))
            time.sleep(RUN_MS / 1000.0)
        return stops

    rows, late, stops = overloaded_pipeline(run, 14, throttle)
    # Angles keep coming while A is overloaded: rows in every slot it runs, none later than the
    # stop before plus LATE_MS (the lateness does not pile up over the six stops: 2.4 s if it did).
    # Measured 401-414 ms, once 529 ms while fusion B's p99 rose to 57 ms (load average ~11). A
    # fusion that catches up at only ~3x real time (300 us of extra work per pair, tried once)
    # fails here: 796 ms.
    for (s, c), (s_next, _) in zip(stops, stops[1:]):
        slot = [l for (seen, _), l in zip(rows, late) if c <= seen <= s_next + 0.01]
        check(slot, f"fusion A: no angle while it ran from +{c - stops[0][0]:.2f} to +{s_next - stops[0][0]:.2f} s")
        check(max(slot) <= 1000.0 * (c - s) + LATE_MS,
              f"fusion A: a row {max(slot):.0f} ms late while throttled (bound: the stop, {1000.0 * (c - s):.0f} ms, "
              f"+ {LATE_MS:.0f} ms)")


TESTS = {
    "fusion_stalled": (t_fusion_stalled, 166),
    "fusion_throttled": (t_fusion_throttled, 167),
}

if __name__ == "__main__":
    sys.exit(main(TESTS))
