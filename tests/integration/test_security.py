#!/usr/bin/env python3
"""DDS Security (PKI-DH, Access-Permissions, AES-GCM-GMAC) with a CA, certificates and signed
documents made by the test. Needs root (loopback capture) and openssl; exits 77 without them.
One test per ctest entry: test_security.py <test>.
security: a secured lockstep pipeline equals jointflow-offline; a granted recorder records every
  angle, a plain one and one from a foreign CA none (each recorder's "<topic>: N received" count at
  exit); no joint id in clear on loopback or in the shm segments, where an unsecured control run
  has it.
Env: JF_BIN_DIR (built executables), JF_SOURCE_DIR (repo). DDS domain 51."""
import os
import re
import shutil
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from harness import TRANSPORT, TestSkipped, check, main  # noqa: E402
from lockstep_fixture import REC, check_lockstep_joint  # noqa: E402
from wire_capture import LoopbackSniffer, ShmScanner  # noqa: E402


def secured_lockstep(run, tag, security, *gateway_args, before_gateway=None):
    """Lockstep gateway -> fitter -> fusion on the bundled recording with `security` in the dds
    block ("" = none), capturing its loopback traffic and reading its shared-memory segments
    meanwhile; returns (fitter, fusion, sniffer, shm scanner)."""
    gw = f'csv {{ path: "{REC}" t_sensor: "thigh" s_sensor: "shank" }}'
    cfg = run.config("LOCKSTEP", gateway=gw, dds_extra=security, name=f"{tag}.pbtxt")
    # The needle is the joint id: every JointAngle sample (one per input row) carries it in clear
    # when unsecured, in both IMU layouts (frames carry no sensor id string). The angles sit in the
    # fusion's segment, so the scanner's snapshot of older segments is taken before it starts.
    shm = ShmScanner(b"knee")
    fitter = run.start(f"{tag}-fitter", "jointflow-fitter", "-c", cfg, "--exit-at-end")
    fusion = run.start(f"{tag}-fusion", "jointflow-fusion", "-c", cfg, "--exit-at-end",
                       "--angles-out", run.path("angles-{joint}.csv"))
    fitter.wait_log("ready")
    fusion.wait_log("ready")
    if before_gateway:
        before_gateway()
    scan = LoopbackSniffer(run.domain, b"knee")
    scan.start()
    shm.start()
    gateway = run.start(f"{tag}-gateway", "jointflow-gateway", "-c", cfg, *gateway_args)
    try:
        for p in (gateway, fitter, fusion):
            check(p.wait_exit(240) == 0, f"{p.name} failed:\n{p.text()[-2000:]}")
    finally:
        scan.stop()
        shm.stop()
    return fitter, fusion, scan, shm


def t_security(run):
    # DDS Security (PKI-DH, Access-Permissions, AES-GCM-GMAC) with a CA, certificates and signed
    # documents made here. A secured lockstep pipeline equals jointflow-offline bit for bit; a
    # recorder with a granted certificate records its angles; a plain recorder and one from a
    # foreign CA get nothing; and no joint id is in clear on the wire (loopback), where an
    # unsecured run of the same pipeline (the control) has it.
    from security_fixture import make_deployment
    if shutil.which("openssl") is None:
        raise TestSkipped("openssl is not installed")
    sec = make_deployment(run.path("pki"), run.domain, "jointflow-ca", ["jointflow-node", "jointflow-recorder"])
    foreign = make_deployment(run.path("foreign"), run.domain, "other-ca", ["intruder"])

    # Where the data travels depends on the transport (JF_IT_TRANSPORT): UDP datagrams on loopback,
    # or the senders' shared-memory segments. The control shows that the check sees the clear text
    # there.
    _, _, scan, shm = secured_lockstep(run, "plain", "")
    if TRANSPORT == "udp":
        check(scan.hits > 300, f"control: {scan.hits} of {scan.datagrams} datagrams of an unsecured run carry the "
                                "joint id in clear (the capture does not see what it should)")
    else:
        check(shm.hits > 0 and scan.user_data == 0,
              f"control: joint id in clear {shm.hits} times in {len(shm.seen)} shm segments of an unsecured run, "
              f"{scan.user_data} data submessages on loopback (expected > 0 and 0)")
    control = (scan.hits, scan.datagrams, shm.hits)

    recorders = {}
    for name, block in (("granted", sec["jointflow-recorder"]), ("plain", ""), ("foreign", foreign["intruder"])):
        cfg = run.config("LIVE", dds_extra=block, name=f"rec-{name}.pbtxt")
        recorders[name] = run.start(f"rec-{name}", "jointflow-record", "-c", cfg, "-o", run.path(f"{name}.mcap"),
                                    "--topic", "jointflow/angle")
    for r in recorders.values():
        r.wait_log("recording")
    # Unpaced: in lockstep the fusion's angle writer waits for a reliable reader that is behind
    # (flow control), the recorder included. The angle topic is VOLATILE, so the granted recorder
    # must have matched the fusion (after the authentication handshake, about a second) first.
    fitter, fusion, scan, shm = secured_lockstep(
        run, "secure", sec["jointflow-node"],
        before_gateway=lambda: recorders["granted"].wait_log(r"jointflow/angle_frame: 1 publisher", 30))
    check("DDS Security on" in fusion.text(), "fusion did not report DDS Security")
    time.sleep(1.0)  # the granted recorder may still be taking the last angles
    counts = {}
    for name, r in recorders.items():
        check(r.stop(20) == 0, f"recorder {name} failed:\n{r.text()[-2000:]}")
        # Angles come in AngleFrames (the fusion's default layout); the recorder counts the angles it
        # unpacked on that topic, and those of per-sample JointAngles on jointflow/angle.
        m = [re.search(rf"jointflow/{t}: (\d+) received", r.text()) for t in ("angle", "angle_frame")]
        counts[name] = sum(int(x.group(1)) for x in m) if all(m) else -1
    n = len(open(REC).read().splitlines()) - 1
    check(counts["granted"] == n, f"the granted recorder got {counts['granted']} of {n} angles")
    check(counts["plain"] == 0 and counts["foreign"] == 0,
          f"unauthenticated recorders received angles: plain {counts['plain']}, foreign CA {counts['foreign']}")
    check(scan.datagrams > 1000 and scan.hits == 0,
          f"security on: {scan.hits} of {scan.datagrams} datagrams carry the joint id in clear")
    check(shm.hits == 0, f"security on: the joint id is in clear {shm.hits} times in the shm segments")
    if TRANSPORT == "shm":
        check(shm.seen, "security on, shm transport: no shared-memory segment was seen")
    check_lockstep_joint(run, fitter, fusion, "knee", REC)
    print(f"secured lockstep equals offline; angles recorded: granted {counts['granted']}, plain 0, foreign CA 0; "
          f"joint id in clear in 0 of {scan.datagrams} datagrams and 0 times in {len(shm.seen)} shm segments "
          f"(unsecured control: {control[0]} of {control[1]} datagrams, {control[2]} times in shm)")


TESTS = {
    "security": (t_security, 51),
}

if __name__ == "__main__":
    sys.exit(main(TESTS))
