#!/usr/bin/env python3
"""UDP input: jointflow-imu-emulator sends a recording (with malformed datagrams mixed in) to the
gateway. One test per ctest entry: test_udp_emulator.py <test>.
udp_emulator: the gateway's [udp-stats] counts equal the emulator's [emulator-stats]; one angle per
  row; and what a recorder took off DDS, exported and run offline, equals jointflow-offline on the
  source file bit for bit.
Env: JF_BIN_DIR (built executables), JF_SOURCE_DIR (repo). DDS domain 46."""
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from harness import BIN, check, main, offline, read_angles, same_file  # noqa: E402
from imu_packets import free_udp_port  # noqa: E402
from lockstep_fixture import REC  # noqa: E402


def t_udp_emulator(run):
    port = free_udp_port()
    cfg = run.config("LIVE", gateway=f'source: SOURCE_UDP udp {{ bind_address: "127.0.0.1" port: {port} }}')
    fitter = run.start("fitter", "jointflow-fitter", "-c", cfg, "--exit-at-end")
    fusion = run.start("fusion", "jointflow-fusion", "-c", cfg, "--exit-at-end", "--angles-out", run.path("angles.csv"))
    # A recorder too: what crossed UDP and DDS, exported and run offline, must give the same angles
    # as the source file run offline (every reading arrived, bit for bit, in order).
    rec = run.start("recorder", "jointflow-record", "-c", cfg, "-o", run.path("udp.mcap"))
    gateway = run.start("gateway", "jointflow-gateway", "-c", cfg, "--exit-at-end", "--wait-readers", "3")
    for p in (fitter, fusion):
        p.wait_log("ready")
    rec.wait_log("recording")
    gateway.wait_log("listening for IMU packets")
    time.sleep(1.0)  # DDS matching between the services (no sample is lost before: UDP waits in the socket)
    emu = run.start("emulator", "jointflow-imu-emulator", "-c", cfg, "--csv", REC, "--rate", "20",
                    "--port", str(port), "--malformed", "25")
    check(emu.wait_exit(120) == 0, "emulator failed")
    e = emu.summary("emulator-stats")
    sent_readings, sent_bad = e["readings"], e["malformed"]
    n = len(open(REC).read().splitlines()) - 1
    check(sent_readings == 2 * n and sent_bad > 0, f"the emulator sent {e}, expected {2 * n} readings, some malformed")
    check(gateway.wait_exit(30) == 0, "gateway failed (or crashed on malformed input)")
    g = gateway.summary("udp-stats")
    check((g["datagrams"], g["readings"], g["malformed"], g["published"]) ==
          (e["datagrams"], sent_readings, sent_bad, sent_readings),
          f"gateway {g}, emulator {e}: every datagram received, every malformed one counted, every reading published")
    check(fusion.wait_exit(30) == 0 and fitter.wait_exit(30) == 0, "fitter/fusion failed")
    rows = read_angles(run.path("angles.csv"))[1:]
    check(len(rows) == n, f"{len(rows)} angles for {n} samples")
    check(sum(r[1] != "nan" for r in rows) > n // 2, "no angles from the UDP input")
    time.sleep(0.5)  # the recorder's last chunk
    check(rec.stop(20) == 0, f"recorder failed:\n{rec.text()[-2000:]}")
    exported = run.path("udp-knee.csv")
    r = subprocess.run([os.path.join(BIN, "jointflow-record"), "export", run.path("udp.mcap"), "--csv", exported,
                        "--joint", "knee"], capture_output=True, text=True, timeout=120)
    check(r.returncode == 0, f"record export failed: {r.stderr}")
    check(same_file(offline(run, exported, "offline-udp.csv"), offline(run, REC, "offline-src.csv")),
          "jointflow-offline on what crossed UDP differs from jointflow-offline on the source CSV")
    print(f"{sent_readings} readings, {sent_bad} malformed dropped, {len(rows)} angles; offline on the recorded "
          f"UDP stream equals offline on the source")


TESTS = {
    "udp_emulator": (t_udp_emulator, 46),
}

if __name__ == "__main__":
    sys.exit(main(TESTS))
