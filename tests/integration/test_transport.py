#!/usr/bin/env python3
"""Transport tests (issue 12). One test per ctest entry: test_transport.py <test>.

shm_data_path: the participant profile jointflow_localhost carries the data over shared memory, not
    over UDP loopback (it used to announce only a UDP locator, see deploy/jointflow-qos.xml). A
    lockstep pipeline runs twice while loopback is captured: with jointflow_localhost_udp (the
    control: the capture must see the data submessages) and with jointflow_localhost (no data
    submessage on loopback, the sensor ids in the shared-memory segments, this domain's port
    segments in /dev/shm); both outputs equal jointflow-offline bit for bit. Needs root (capture).

Env: JF_BIN_DIR (built executables), JF_SOURCE_DIR (repo). DDS domains 200-209."""
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from harness import check, main, shm_segments  # noqa: E402
from lockstep_fixture import REC, check_lockstep_joint  # noqa: E402
from wire_capture import LoopbackSniffer, ShmScanner  # noqa: E402


def lockstep_captured(run, profile):
    """Lockstep pipeline on the bundled recording with one participant profile, loopback captured
    and shm segments read meanwhile; checks the output against jointflow-offline."""
    gw = f'csv {{ path: "{REC}" t_sensor: "thigh" s_sensor: "shank" }}'
    cfg = run.config("LOCKSTEP", gateway=gw, profile=profile, name=f"{profile}.pbtxt")
    shm = ShmScanner(b"knee")
    fitter = run.start(f"{profile}-fitter", "jointflow-fitter", "-c", cfg, "--exit-at-end")
    fusion = run.start(f"{profile}-fusion", "jointflow-fusion", "-c", cfg, "--exit-at-end",
                       "--angles-out", run.path("angles-{joint}.csv"))
    fitter.wait_log("ready")
    fusion.wait_log("ready")
    # The joint id: every angle carries it (IMU frames carry sensor indices, not ids). The scanner's
    # snapshot of older segments must predate the fusion's segment, where the angles sit.
    scan = LoopbackSniffer(run.domain, b"knee")
    scan.start()
    shm.start()
    gateway = run.start(f"{profile}-gateway", "jointflow-gateway", "-c", cfg)
    ports = set()
    try:
        while gateway.p.poll() is None:
            ports |= shm_segments(run.domain)
            time.sleep(0.2)
        for p in (gateway, fitter, fusion):
            check(p.wait_exit(240) == 0, f"{p.name} failed:\n{p.text()[-2000:]}")
    finally:
        scan.stop()
        shm.stop()
    check_lockstep_joint(run, fitter, fusion, "knee", REC)
    return scan, shm, ports


def t_shm_data_path(run):
    n = len(open(REC).read().splitlines()) - 1
    udp, udp_shm, _ = lockstep_captured(run, "jointflow_localhost_udp")
    # With IMU frames, one DATA submessage per tick to each of the two readers, plus parameters and
    # boundaries: 14,974 for 5,858 ticks measured. (Before dds.data_sharing existed, Fast DDS' AUTO
    # data-sharing carried the frames outside UDP and the capture saw 814.) The floor is one per
    # tick: a capture that misses the frames cannot reach it.
    check(udp.user_data >= n, f"control (UDP profile): {udp.user_data} data submessages on loopback for "
                              f"{n} ticks ({2 * n} IMU readings): the frames are not on UDP")
    shm_run, shm, ports = lockstep_captured(run, "jointflow_localhost")
    check(shm_run.datagrams > 0, "no discovery datagram on loopback (the capture sees nothing)")
    check(shm_run.user_data == 0, f"SHM profile: {shm_run.user_data} data submessages went over UDP loopback")
    check(shm.hits > 0, f"SHM profile: the joint id is in none of the {len(shm.seen)} shared-memory segments")
    check(ports, "SHM profile: no shared-memory port segment of this domain in /dev/shm")
    for name, scanner in (("UDP", udp_shm), ("SHM", shm)):
        check(not scanner.datasharing, f"{name} profile: Fast DDS data-sharing pools appeared although "
                                       f"dds.data_sharing is off: {sorted(scanner.datasharing)}")
    print(f"UDP profile: {udp.user_data} data submessages in {udp.datagrams} loopback datagrams; "
          f"SHM profile: 0 data submessages in {shm_run.datagrams} loopback datagrams (discovery), joint id "
          f"{shm.hits} times in {len(shm.seen)} shm segments, {len(ports)} port segments; both equal offline")


TESTS = {
    "shm_data_path": (t_shm_data_path, 200),
}

if __name__ == "__main__":
    sys.exit(main(TESTS))
