#!/usr/bin/env python3
"""Lossy links (issue 9, section 4). This kernel has no netem, so every process of these tests
runs on Fast DDS' test UDPv4 transport, which drops a share of the datagrams it sends (every kind:
data, heartbeats, acknacks, gaps, discovery), switched on by the TEST-ONLY environment variable
JOINTFLOW_TEST_UDP_LOSS_PERCENT (no shared memory then: everything crosses the lossy transport).
    test_lossy_links.py <test>
lossy_lockstep: lockstep over 10 % datagram loss: RELIABLE repairs every loss, so the output still
  equals jointflow-offline bit for bit.
lossy_best_effort: live mode with dds.imu_best_effort over 10 % loss: samples are lost, and every
  one is counted: 2 x angles + unpaired + invalid + missing = what the gateway published.
Env: JF_BIN_DIR (built executables), JF_SOURCE_DIR (repo)."""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from harness import check, main, read_angles  # noqa: E402

from lockstep_fixture import REC, lockstep_pipeline, check_lockstep_joint  # noqa: E402

LOSS = "10"


def lossy(run):
    os.environ["JOINTFLOW_TEST_UDP_LOSS_PERCENT"] = LOSS  # inherited by every process started below


def check_lossy_transport(*procs):
    for p in procs:
        check(f"TEST ONLY: UDP transport dropping {LOSS} % of sent datagrams" in p.text(),
              f"{p.name} is not on the lossy test transport")


def t_lossy_lockstep(run):
    lossy(run)
    gateway, fitter, fusion = lockstep_pipeline(run, [(REC, "thigh", "shank")], [("knee", "thigh", "shank")],
                                                ("thigh", "shank"))
    check_lossy_transport(gateway, fitter, fusion)
    check_lockstep_joint(run, fitter, fusion, "knee", REC)
    print(f"lockstep over {LOSS} % datagram loss equals jointflow-offline")


def t_lossy_best_effort(run):
    lossy(run)
    # IMU frames (the default layout). They used to lose nothing here: Fast DDS' AUTO data-sharing
    # carried them outside the lossy UDP transport; dds.data_sharing (off) ended that.
    cfg = run.config("LIVE", gateway="source: SOURCE_SIM rate: 4 sim { duration_s: 30 rate_hz: 100 }",
                     dds_extra="imu_best_effort: true")
    fitter = run.start("fitter", "jointflow-fitter", "-c", cfg)
    fusion = run.start("fusion", "jointflow-fusion", "-c", cfg, "--angles-out", run.path("angles.csv"))
    fitter.wait_log("ready")
    fusion.wait_log("ready")
    gateway = run.start("gateway", "jointflow-gateway", "-c", cfg, "--wait-readers", "2")
    check(gateway.wait_exit(90) == 0, "gateway failed")
    check_lossy_transport(gateway, fitter, fusion)
    g = gateway.summary("replay-stats")
    check(g["write_failures"] == 0, f"gateway: {g}")
    published = g["samples"]
    fu = fusion.summary("end-of-stream", 30, joint="knee")
    angles, unpaired, invalid, missing = fu["angles"], fu["unpaired"], fu["invalid"], fu["missing"]
    fi = fitter.summary("end-of-stream", 30, joint="knee")
    f_pairs, f_unpaired, f_missing = fi["samples"], fi["unpaired"], fi["missing"]
    check(fusion.stop(20) == 0 and fitter.stop(20) == 0, "fitter/fusion did not stop cleanly")
    rows = read_angles(run.path("angles.csv"))[1:]
    check(len(rows) == angles, f"fusion says {angles} angles, its CSV has {len(rows)}")
    # Every published sample is in an angle (two per angle), unpaired, invalid or counted missing.
    check(2 * angles + unpaired + invalid + missing == published,
          f"fusion: {angles} angles, {unpaired} unpaired, {invalid} invalid, {missing} missing != {published} published")
    check(2 * f_pairs + f_unpaired + f_missing == published,
          f"fitter: {f_pairs} pairs, {f_unpaired} unpaired, {f_missing} missing != {published} published")
    # The loss is real, not a transport that drops nothing, and it is all counted. Fast DDS' test
    # transport drops every tenth datagram it sends rather than a random tenth: in 3 runs with
    # frames the two readers lost 1198 + 2, 232 + 968 and 0 + 1200 samples, always 1200 of the
    # 12,000 sent to them, split by the phase of that counter. So the bound is on both readers
    # together, near the measured 10.0 %.
    # Samples sent before a reader's side of the match (discovery crosses the lossy transport too,
    # and the gateway cannot see that side: it waits 250 ms after its own match) are lost as well,
    # and counted in `missing`, but they are not the 10 % under test: a fresh-clone CI run lost
    # 247 per sensor that way in the fusion (1668 of 12,000 in all: 1174 + 2 x 247). They are
    # reported apart ("before the first or after the last one received never arrived") and taken
    # out of the bound; the identities above still include them.
    def unseen_at_edges(proc):
        return sum(int(n) for n in re.findall(r"sensor \S+: (\d+) IMU sample\(s\) before the first or after the last",
                                              proc.text()))
    edges = unseen_at_edges(fusion) + unseen_at_edges(fitter)
    check(edges <= 0.2 * 2 * published, f"{edges} samples lost before the readers matched (more than 20 %)")
    lost = missing + f_missing - edges
    check(0.08 * 2 * published <= lost <= 0.12 * 2 * published,
          f"{lost} of 2 x {published} samples lost at {LOSS} % datagram loss after the readers matched "
          f"(fusion {missing}, fitter {f_missing}, {edges} before the match)")
    print(f"fusion: {published} published = 2 x {angles} angles + {unpaired} unpaired + {invalid} invalid + "
          f"{missing} missing ({100.0 * missing / published:.1f} %); fitter: {f_missing} missing")


TESTS = {
    "lossy_lockstep": (t_lossy_lockstep, 132),
    "lossy_best_effort": (t_lossy_best_effort, 133),
}

if __name__ == "__main__":
    sys.exit(main(TESTS))
