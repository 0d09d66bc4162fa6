#!/usr/bin/env python3
"""The live fitter's fits run in the background (issue 12; services/common process.hpp
run_thread_in_background, docs/SERVICES-BENCH.md "The fitter in the background").
One test per ctest entry: test_fitter_priority.py <test>.

fitter_priority: a live fitter's main thread (the fits) runs SCHED_IDLE once it is ready, while its
    DDS threads keep the normal policy (they drain the transport; a fit that falls behind loses
    its own samples, counted, instead of backing up the gateway); with
    live { fitter_normal_priority: true }, with live { fitter_failover: true } and in lockstep
    every thread stays SCHED_OTHER.

Env: JF_BIN_DIR (built executables), JF_SOURCE_DIR (repo). DDS domain 227."""
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from harness import check, main  # noqa: E402

SCHED_OTHER, SCHED_IDLE = 0, 5
POLICY_NAMES = {SCHED_OTHER: "SCHED_OTHER", 3: "SCHED_BATCH", SCHED_IDLE: "SCHED_IDLE"}


def policies(pid):
    """{tid: scheduling policy} of every thread of a process (/proc/PID/task/TID/stat, field 41)."""
    out = {}
    for tid in os.listdir(f"/proc/{pid}/task"):
        with open(f"/proc/{pid}/task/{tid}/stat") as f:
            stat = f.read()
        fields = stat[stat.rindex(")") + 2:].split()  # after "pid (comm) "; field 3 is fields[0]
        out[int(tid)] = int(fields[41 - 3])
    return out


def fitter_policies(run, name, mode, extra=""):
    cfg = run.config(mode, gateway="source: SOURCE_SIM rate: 1 sim { duration_s: 30 rate_hz: 100 }",
                     extra=extra, name=f"{name}.pbtxt")
    fitter = run.start(name, "jointflow-fitter", "-c", cfg)
    fitter.wait_log("ready")
    time.sleep(0.5)  # past the line after "ready" that sets the policy
    pol = policies(fitter.p.pid)
    fitter.stop()
    check(fitter.wait_exit(30) == 0, f"{name}: fitter failed:\n{fitter.text()[-2000:]}")
    return fitter, pol


def describe(pol):
    return ", ".join(f"{tid}: {POLICY_NAMES.get(p, p)}" for tid, p in sorted(pol.items()))


def t_fitter_priority(run):
    fitter, pol = fitter_policies(run, "live", "LIVE")
    main_tid = fitter.p.pid
    check(pol.get(main_tid) == SCHED_IDLE, f"live fitter: main thread not SCHED_IDLE ({describe(pol)})")
    others = {t: p for t, p in pol.items() if t != main_tid}
    check(len(others) >= 2 and all(p == SCHED_OTHER for p in others.values()),
          f"live fitter: the DDS threads must keep SCHED_OTHER ({describe(pol)})")
    check("fits run in the background (SCHED_IDLE" in fitter.text(), "live fitter: no log line for the policy")

    _, pol = fitter_policies(run, "normal", "LIVE", extra="live { fitter_normal_priority: true }\n")
    check(all(p == SCHED_OTHER for p in pol.values()),
          f"live fitter with fitter_normal_priority: {describe(pol)}")

    # Fail-over: the main thread writes the takeover's parameters, which is latency-bound.
    _, pol = fitter_policies(run, "failover", "LIVE", extra="live { fitter_failover: true }\n")
    check(all(p == SCHED_OTHER for p in pol.values()), f"live fitter with fitter_failover: {describe(pol)}")

    lock, pol = fitter_policies(run, "lockstep", "LOCKSTEP")
    check(all(p == SCHED_OTHER for p in pol.values()), f"lockstep fitter: {describe(pol)}")
    check("in the background" not in lock.text(), "lockstep fitter logged a background policy")
    print(f"live fitter: main thread SCHED_IDLE, {len(others)} other threads SCHED_OTHER; "
          f"normal priority, fail-over and lockstep: every thread SCHED_OTHER")


TESTS = {
    "fitter_priority": (t_fitter_priority, 227),
}

if __name__ == "__main__":
    sys.exit(main(TESTS))
