#!/usr/bin/env python3
"""Fleets stay apart (issue 9, section 3). One ctest entry per test:
    test_fleets.py <test>
two_systems: two lockstep pipelines on ONE domain with identical sensor and joint ids but different
  dds.system_id, run at the same time on two different recordings: each output equals
  jointflow-offline of its own recording bit for bit, and nobody reports a second publisher.
  Without the system_id partition the two cross-talk (each fusion got both gateways' samples).
duplicate_publisher: inside one system, a gateway that is restarted is a takeover (no error); two
  gateways publishing the same sensors at once, and two fitters for the same joint, are reported
  loudly by the fitter and the fusion (error naming both GUID prefixes, a counter at exit).
Env: JF_BIN_DIR (built executables), JF_SOURCE_DIR (repo)."""
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from harness import BIN, DATA, check, main  # noqa: E402

from lockstep_fixture import check_lockstep_joint  # noqa: E402

RECS = {"exo-A": os.path.join(DATA, "openaxes_circle-100.csv"), "exo-B": os.path.join(DATA, "openaxes_circle-150.csv")}
TWO = r"TWO PUBLISHERS at once \(GUID prefixes ([0-9a-f.]+) and ([0-9a-f.]+)\)"


def t_two_systems(run):
    procs = {}
    for sys_id, rec in RECS.items():
        gw = f'csv {{ path: "{rec}" t_sensor: "thigh" s_sensor: "shank" }}'
        cfg = run.config("LOCKSTEP", gateway=gw, dds_extra=f'system_id: "{sys_id}"', name=f"{sys_id}.pbtxt")
        fitter = run.start(f"{sys_id}-fitter", "jointflow-fitter", "-c", cfg, "--exit-at-end")
        fusion = run.start(f"{sys_id}-fusion", "jointflow-fusion", "-c", cfg, "--exit-at-end",
                           "--angles-out", run.path(f"{sys_id}-angles-{{joint}}.csv"))
        procs[sys_id] = [cfg, fitter, fusion]
    for cfg, fitter, fusion in procs.values():
        fitter.wait_log("ready")
        fusion.wait_log("ready")
    for sys_id, p in procs.items():  # both gateways at once: the runs overlap all the way
        p.append(run.start(f"{sys_id}-gateway", "jointflow-gateway", "-c", p[0]))
    for sys_id, (_, fitter, fusion, gateway) in procs.items():
        for p in (gateway, fitter, fusion):
            check(p.wait_exit(240) == 0, f"{p.name} failed:\n{p.text()[-2000:]}")
            check("TWO PUBLISHERS" not in p.text(), f"{p.name} reports a second publisher:\n{p.text()[-2000:]}")
            check(f"system '{sys_id}' (DDS partition)" in p.text(), f"{p.name} does not name its system")
    for sys_id, (_, fitter, fusion, _) in procs.items():
        # check_lockstep_joint reads angles-{joint}.csv: give it this system's file under that name.
        os.replace(run.path(f"{sys_id}-angles-knee.csv"), run.path("angles-knee.csv"))
        check_lockstep_joint(run, fitter, fusion, "knee", RECS[sys_id])
        print(f"{sys_id}: lockstep output equals jointflow-offline of {os.path.basename(RECS[sys_id])}")
    # Config checks of the new fields: a wildcard system id would match every partition.
    for value, msg in (('system_id: "exo*"', "dds.system_id: only A-Z a-z 0-9 . _ - allowed (found '*')"),
                       ('discovery_server: "10.0.0.1"', "dds.discovery_server: must be IPv4 'a.b.c.d:port'"),
                       ('discovery_server: "10.0.0.300:11811"', "dds.discovery_server: must be IPv4"),
                       ('discovery_server: "10.0.0.1:0"', "dds.discovery_server: must be IPv4"),
                       ('discovery_server: "10.0.0.1:11811" discovery_server_id: 256',
                        "dds.discovery_server_id must be in [0, 255]")):
        bad = run.config("LIVE", dds_extra=value, name="bad.pbtxt")
        r = subprocess.run([os.path.join(BIN, "jointflow-fitter"), "-c", bad], capture_output=True, text=True,
                           timeout=20)
        check(r.returncode == 2 and f"{bad}:4:" in r.stderr and msg in r.stderr,
              f"{value}: exit {r.returncode}, message {r.stderr!r}")


# The gateway publishes ImuFrames (gateway.imu_layout default FRAMES): its one instance is watched.
# The group keeps the regex's group numbers as they were with "sensor (thigh|shank)".
IMU_KEY = r"gateway (frames) on jointflow/imu_frame"
IMU_KEY_NC = r"gateway frames on jointflow/imu_frame"


def t_duplicate_publisher(run):
    sim = "source: SOURCE_SIM rate: 4 sim {{ duration_s: {} rate_hz: 100 seed: {} }}"
    cfg1 = run.config("LIVE", gateway=sim.format(8, 1), dds_extra='system_id: "exo-A"', name="g1.pbtxt")
    cfg2 = run.config("LIVE", gateway=sim.format(20, 2), dds_extra='system_id: "exo-A"', name="g2.pbtxt")
    # 1. A gateway, stopped, then at once another one: a restart (takeover), not a conflict.
    fitter = run.start("fitter", "jointflow-fitter", "-c", cfg1)
    fusion = run.start("fusion", "jointflow-fusion", "-c", cfg1)
    fitter.wait_log("ready")
    fusion.wait_log("ready")
    g1 = run.start("gateway1", "jointflow-gateway", "-c", cfg1, "--wait-readers", "2")
    check(g1.wait_exit(60) == 0, "gateway1 failed")
    g2 = run.start("gateway2", "jointflow-gateway", "-c", cfg1, "--wait-readers", "2")
    for p in (fitter, fusion):
        p.wait_log(IMU_KEY_NC + r": a new publisher \(GUID prefix [0-9a-f.]+\) took over", 30)
    check(g2.wait_exit(60) == 0, "gateway2 failed")
    for p in (fitter, fusion):
        check(p.stop(20) == 0, f"{p.name} did not stop cleanly")
        check("TWO PUBLISHERS" not in p.text() and "[publishers]" not in p.text(),
              f"{p.name}: a restarted gateway was reported as a second one:\n{p.text()[-2000:]}")
    # 2. Two gateways for the same sensors at once, and two fitters for the same joint.
    fitter = run.start("fitter-b", "jointflow-fitter", "-c", cfg2)
    fitter2 = run.start("fitter2-b", "jointflow-fitter", "-c", cfg2)
    fusion = run.start("fusion-b", "jointflow-fusion", "-c", cfg2)
    for p in (fitter, fitter2, fusion):
        p.wait_log("ready")
    g3 = run.start("gateway3", "jointflow-gateway", "-c", cfg2, "--wait-readers", "3")
    g4 = run.start("gateway4", "jointflow-gateway", "-c", cfg2, "--wait-readers", "3")
    for p in (fitter, fusion):
        m = p.wait_log(IMU_KEY + ": " + TWO, 30)
        check(m.group(2) != m.group(3), f"{p.name}: the two publishers have the same GUID prefix {m.group(2)}")
    m = fusion.wait_log(r"joint knee on jointflow/params: " + TWO, 30)
    check(m.group(1) != m.group(2), "fusion: the two fitters have the same GUID prefix")
    check(g3.wait_exit(60) == 0 and g4.wait_exit(60) == 0, "gateway3/4 failed")
    for p in (fitter, fitter2, fusion):
        check(p.stop(20) == 0, f"{p.name} did not stop cleanly")
    for p in (fitter, fusion):
        text = p.text()
        check(len(re.findall(IMU_KEY_NC + r": TWO PUBLISHERS", text)) == 1,
              f"{p.name}: the error is not logged exactly once per sensor")
        m = re.search(r"\[publishers\] " + IMU_KEY_NC + r": (\d+) switches", text)
        check(m and int(m.group(1)) > 10, f"{p.name}: no switch count at exit ({m.group(0) if m else None})")
        print(f"{p.name}: {m.group(0)}")
    m = re.search(r"\[publishers\] joint knee on jointflow/params: (\d+) switches", fusion.text())
    check(m and int(m.group(1)) > 0, "fusion: no fitter switch count at exit")
    print(f"fusion: {m.group(0)}")


TESTS = {
    "two_systems": (t_two_systems, 130),
    "duplicate_publisher": (t_duplicate_publisher, 131),
}

if __name__ == "__main__":
    sys.exit(main(TESTS))
