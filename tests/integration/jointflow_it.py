#!/usr/bin/env python3
"""jointflow multi-process integration tests. One test per ctest entry:
    jointflow_it.py <test>
Env: JF_BIN_DIR (built executables), JF_SOURCE_DIR (repo)."""
import glob
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from harness import (BIN, DATA, TRANSPORT, TestSkipped, check, main, offline, read_angles, same_file,  # noqa: E402
                     versions_change_only_at_boundaries)
from imu_packets import free_udp_port  # noqa: E402

REC = os.path.join(DATA, "openaxes_circle-100.csv")


def lockstep_pipeline(run, csv_sources, joints, sensors, gateway_extra=""):
    """Starts fitter + fusion (lockstep, --exit-at-end) and the gateway; returns the processes."""
    gw = " ".join(f'csv {{ path: "{p}" t_sensor: "{t}" s_sensor: "{s}" }}' for p, t, s in csv_sources)
    gw += " " + gateway_extra
    cfg = run.config("LOCKSTEP", sensors=sensors, joints=joints, gateway=gw)
    fitter = run.start("fitter", "jointflow-fitter", "-c", cfg, "--exit-at-end")
    fusion = run.start("fusion", "jointflow-fusion", "-c", cfg, "--exit-at-end",
                       "--angles-out", run.path("angles-{joint}.csv"))
    fitter.wait_log("ready")
    fusion.wait_log("ready")
    gateway = run.start("gateway", "jointflow-gateway", "-c", cfg)
    for p in (gateway, fitter, fusion):
        check(p.wait_exit(240) == 0, f"{p.name} failed:\n{p.text()[-2000:]}")
    return gateway, fitter, fusion


def grid_samples(csv_in):
    """The fitter's default check grid for this file: 0.25 s at the rate of its first 8 time
    stamps (25 samples at 100 Hz, 31 at 125 Hz; both divide the default window there)."""
    with open(csv_in) as f:
        hdr = f.readline().strip().split(",")
        ti = hdr.index("t")
        t = [float(f.readline().split(",")[ti]) for _ in range(8)]
    dt = sorted(b - a for a, b in zip(t, t[1:]))[3]
    return max(8, round(0.25 / dt))


def check_lockstep_joint(run, fitter, fusion, joint, csv_in, check_every=None):
    check_every = check_every or grid_samples(csv_in)
    rows = read_angles(run.path(f"angles-{joint}.csv"))
    n = len(rows) - 1
    ref = offline(run, csv_in, f"offline-{joint}.csv")
    check(len(read_angles(ref)) - 1 == n, f"{joint}: {n} angles, offline has {len(read_angles(ref)) - 1}")
    # Every sample delivered and an angle published for it.
    m = re.search(rf"joint {joint}: end of stream, (\d+) angles published \((\d+) unpaired", fusion.text())
    check(m and int(m.group(1)) == n and m.group(2) == "0", f"{joint}: fusion did not publish every angle")
    # Every boundary (each window and each check between) has its parameters published.
    m = re.search(rf"joint {joint}: end of stream after (\d+) samples, (\d+) boundaries published", fitter.text())
    check(m and int(m.group(1)) == n and int(m.group(2)) == n // check_every,
          f"{joint}: expected {n // check_every} boundaries, fitter says {m.groups() if m else None}")
    err = versions_change_only_at_boundaries(rows, check_every)
    check(err is None, f"{joint}: {err}")
    check(same_file(run.path(f"angles-{joint}.csv"), ref), f"{joint}: lockstep output differs from jointflow-offline")
    versions = {r[4] for r in rows[1:]}
    check(len(versions) > 2, f"{joint}: parameters never changed ({versions})")


def t_lockstep_recording(run):
    _, fitter, fusion = lockstep_pipeline(run, [(REC, "thigh", "shank")], [("knee", "thigh", "shank")],
                                          ("thigh", "shank"))
    # 125 Hz: the grid derived from the rate is 31 samples (0.25 s), the window 620.
    check(grid_samples(REC) == 31, "openaxes_circle-100 is a 125 Hz recording")
    check_lockstep_joint(run, fitter, fusion, "knee", REC)


def t_lockstep_simulated(run):
    sim_csv = run.path("sim.csv")
    r = subprocess.run([os.path.join(BIN, "jointflow-sim"), "--out", sim_csv, "--duration", "60", "--rate", "100",
                        "--seed", "3"], capture_output=True, text=True, timeout=120)
    check(r.returncode == 0, f"jointflow-sim failed: {r.stderr}")
    _, fitter, fusion = lockstep_pipeline(run, [(sim_csv, "thigh", "shank")], [("knee", "thigh", "shank")],
                                          ("thigh", "shank"))
    check_lockstep_joint(run, fitter, fusion, "knee", sim_csv)


def t_two_joints_shared_sensor(run):
    # knee = (thigh, shank) from one recording; ankle = (shank, foot): its T columns are the knee's
    # S columns (the same shank sensor), its S columns come from a second recording.
    a = open(REC).read().splitlines()
    b = open(os.path.join(DATA, "openaxes_circle-150.csv")).read().splitlines()
    n = min(len(a), len(b))
    hdr = a[0].split(",")
    ti = [hdr.index(c) for c in ("gyr_t_x", "gyr_t_y", "gyr_t_z", "acc_t_x", "acc_t_y", "acc_t_z")]
    si = [hdr.index(c) for c in ("gyr_s_x", "gyr_s_y", "gyr_s_z", "acc_s_x", "acc_s_y", "acc_s_z")]
    hb = b[0].split(",")
    sbi = [hb.index(hdr[i]) for i in si]
    knee, ankle = [a[0]], [a[0]]
    for k in range(1, n):
        ra, rb = a[k].split(","), b[k].split(",")
        knee.append(a[k])
        row = list(ra)
        for dst, src in zip(ti, si):
            row[dst] = ra[src]
        for dst, src in zip(si, sbi):
            row[dst] = rb[src]
        ankle.append(",".join(row))
    kp, ap = run.path("knee.csv"), run.path("ankle.csv")
    open(kp, "w").write("\n".join(knee) + "\n")
    open(ap, "w").write("\n".join(ankle) + "\n")
    _, fitter, fusion = lockstep_pipeline(
        run, [(kp, "thigh", "shank"), (ap, "", "foot")],
        [("knee", "thigh", "shank"), ("ankle", "shank", "foot")], ("thigh", "shank", "foot"))
    check_lockstep_joint(run, fitter, fusion, "knee", kp)
    check_lockstep_joint(run, fitter, fusion, "ankle", ap)


def t_lockstep_batch_ticks(run):
    # ImuFrames of 7 ticks x 3 sensors (a sensor shared by two joints): the batching (and the
    # partial frame flushed whenever the gateway waits for its consumers, and at the end) must not
    # change one bit of either joint's angles. 7 divides neither the rows nor the 256-row window.
    _, fitter, fusion = lockstep_pipeline(run, [(REC, "thigh", "shank")], [("knee", "thigh", "shank")],
                                          ("thigh", "shank"), gateway_extra="batch_ticks: 7")
    gateway_text = run.procs[-1].text()
    check("publishing ImuFrames on jointflow/imu_frame (7 tick(s) per frame)" in gateway_text,
          "the gateway did not publish 7-tick frames")
    m = re.search(r"published (\d+) samples \(0 write failures\) in [0-9.]+ s, (\d+) frames", gateway_text)
    check(m is not None, "no frame count in the gateway log")
    print(m.group(0))
    rows = int(m.group(1)) // 2
    # rows / 7 full frames, plus a partial one each time the gateway waits for its consumers (at
    # most once per 32-row progress report: rows / 32) and the end-of-stream frame. Unbatched
    # frames would be `rows`.
    check(int(m.group(2)) <= rows // 7 + rows // 32 + 2, f"not batched 7 ticks per frame: {m.group(0)}")
    check_lockstep_joint(run, fitter, fusion, "knee", REC)


def t_lockstep_per_reading(run):
    # The layout before frames (one ImuSample per reading, keyed by sensor id) is kept as an option;
    # the consumers still take it, and lockstep still equals jointflow-offline.
    _, fitter, fusion = lockstep_pipeline(run, [(REC, "thigh", "shank")], [("knee", "thigh", "shank")],
                                          ("thigh", "shank"), gateway_extra="imu_layout: IMU_LAYOUT_PER_READING")
    check("publishing one ImuSample per reading on jointflow/imu" in run.procs[-1].text(),
          "the gateway did not publish per reading")
    check_lockstep_joint(run, fitter, fusion, "knee", REC)


def t_fitter_killed(run):
    # Live mode, simulator in 4x real time (60 s -> 15 s). SIGKILL the fitter mid-run, restart it.
    cfg = run.config("LIVE", gateway="source: SOURCE_SIM rate: 4 sim { duration_s: 60 rate_hz: 100 }")
    fitter = run.start("fitter", "jointflow-fitter", "-c", cfg)
    fusion = run.start("fusion", "jointflow-fusion", "-c", cfg, "--exit-at-end", "--angles-out", run.path("angles.csv"))
    fitter.wait_log("ready")
    fusion.wait_log("ready")
    gateway = run.start("gateway", "jointflow-gateway", "-c", cfg, "--wait-readers", "2")
    fitter.wait_log(r"\[params\] joint=knee version=2", 30)
    time.sleep(0.5)
    run.killed = True
    fitter.kill()
    t_kill = time.time()
    time.sleep(3.0)
    fitter2 = run.start("fitter2", "jointflow-fitter", "-c", cfg)
    fitter2.wait_log(r"\[params\] joint=knee version=1", 30)
    check(gateway.wait_exit(60) == 0, "gateway failed")
    check(fusion.wait_exit(30) == 0, "fusion failed")
    fitter2.stop()
    rows = read_angles(run.path("angles.csv"))[1:]
    check(len(rows) == 6000, f"expected 6000 angles, got {len(rows)}")
    status = [r[5] for r in rows]
    first_stale = status.index("stale") if "stale" in status else -1
    check(first_stale > 0, "fusion never marked its angles stale while the fitter was down")
    check(all(r[1] != "nan" for r in rows[first_stale:]), "angles stopped flowing while the fitter was down")
    v_before = int(rows[first_stale][4])
    after = [i for i in range(first_stale, len(rows)) if status[i] == "tracking" and int(rows[i][4]) > v_before]
    check(after, "fusion never adopted the restarted fitter's parameters")
    check(all(status[i] != "stale" for i in range(after[0], len(rows))), "still stale after adopting new parameters")
    check(re.search(r"adopting parameters of a new fitter session", fusion.text()), "no new-session adoption logged")
    err = versions_change_only_at_boundaries([[]] + rows)
    check(err is None, err)
    print(f"stale from sample {first_stale}, restarted fitter's parameters from sample {after[0]} "
          f"(version {rows[after[0]][4]}); fitter down for 3 s")


def t_late_fusion(run):
    # Gateway + fitter run a short simulation to its end; a fusion started afterwards must get
    # the last parameters at once (TRANSIENT_LOCAL, KEEP_LAST 1 per joint).
    cfg = run.config("LIVE", gateway="source: SOURCE_SIM rate: 10 sim { duration_s: 30 rate_hz: 100 }")
    fitter = run.start("fitter", "jointflow-fitter", "-c", cfg)
    fitter.wait_log("ready")
    gateway = run.start("gateway", "jointflow-gateway", "-c", cfg, "--wait-readers", "1")
    check(gateway.wait_exit(60) == 0, "gateway failed")
    m = fitter.wait_log(r"joint knee: end of stream after \d+ samples, \d+ boundaries published .* last version (\d+)", 20)
    last = m.group(1)
    t0 = time.time()
    fusion = run.start("fusion", "jointflow-fusion", "-c", cfg)
    m = fusion.wait_log(r"\[received\] joint=knee session=\w+ version=(\d+) boundary=\d+ status=\w+ has_params=1", 10)
    dt = time.time() - t0
    check(m.group(1) == last, f"late fusion got version {m.group(1)}, the fitter's last is {last}")
    check(dt < 5.0, f"late fusion needed {dt:.1f} s")
    print(f"late fusion received version {last} {dt:.2f} s after start")
    fusion.stop()
    fitter.stop()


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
    m = emu.wait_log(r"\[emulator-stats\] datagrams=(\d+) readings=(\d+) malformed=(\d+)")
    sent_readings, sent_bad = int(m.group(2)), int(m.group(3))
    check(gateway.wait_exit(30) == 0, "gateway failed (or crashed on malformed input)")
    g = gateway.wait_log(r"\[udp-stats\] datagrams=(\d+) readings=(\d+) malformed=(\d+) published=(\d+)")
    check(int(g.group(2)) == sent_readings, f"gateway got {g.group(2)} readings, emulator sent {sent_readings}")
    check(int(g.group(3)) == sent_bad, f"gateway counted {g.group(3)} malformed, emulator sent {sent_bad}")
    check(int(g.group(4)) == sent_readings, "gateway did not publish every reading")
    check(fusion.wait_exit(30) == 0 and fitter.wait_exit(30) == 0, "fitter/fusion failed")
    rows = read_angles(run.path("angles.csv"))[1:]
    n = len(open(REC).read().splitlines()) - 1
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


def t_live_best_effort(run):
    # dds.imu_best_effort: live mode with BEST_EFFORT IMU samples. Best effort may lose samples on a
    # loaded machine; what must hold is that every loss is counted, that the first sample (the gateway waits for the readers to match it) and the
    # end-of-stream marker (the writer keeps its samples alive at exit) arrive, and that
    # parameters are fitted and adopted. Before those two fixes, 2 of 5 runs beside 4 busy loops
    # lost the end-of-stream marker and 1 of 7 the first sample.
    cfg = run.config("LIVE", gateway="source: SOURCE_SIM rate: 4 sim { duration_s: 30 rate_hz: 100 }",
                     dds_extra="imu_best_effort: true")
    fitter = run.start("fitter", "jointflow-fitter", "-c", cfg)
    fusion = run.start("fusion", "jointflow-fusion", "-c", cfg, "--angles-out", run.path("angles.csv"))
    fitter.wait_log("ready")
    fusion.wait_log("ready")
    gateway = run.start("gateway", "jointflow-gateway", "-c", cfg, "--wait-readers", "2")
    check(gateway.wait_exit(60) == 0, "gateway failed")
    # The gateway writes frames (the default layout); the consumers read both layouts.
    check("jointflow/imu_frame writer: BEST_EFFORT" in gateway.text()
          and all(f"{t} reader: BEST_EFFORT" in p.text() for p in (fusion, fitter)
                  for t in ("jointflow/imu", "jointflow/imu_frame")), "IMU endpoints are not BEST_EFFORT")
    m = fusion.wait_log(r"joint knee: end of stream, (\d+) angles published \((\d+) unpaired, \d+ invalid, (\d+) missing",
                        20)
    angles, unpaired, missing = int(m.group(1)), int(m.group(2)), int(m.group(3))
    check(fusion.stop(20) == 0 and fitter.stop(20) == 0, "fitter/fusion did not stop cleanly")
    rows = read_angles(run.path("angles.csv"))[1:]
    check(len(rows) == angles, f"fusion says {angles} angles, its CSV has {len(rows)}")
    check(float(rows[0][0]) == 0.0, f"the first sample was lost (first angle at t={rows[0][0]})")
    # Each of the 6000 samples is in an angle (two per angle), unpaired (its partner was lost) or missing.
    check(2 * angles + unpaired + missing == 6000,
          f"losses not accounted for: {angles} angles, {unpaired} unpaired, {missing} missing of 2 x 3000 samples")
    check(missing <= 30, f"{missing} of 6000 IMU samples lost on loopback at 2 x 400 Hz (more than 0.5 %)")
    versions = {r[4] for r in rows}
    check(len(versions) > 1 and any(r[5] == "tracking" for r in rows), f"parameters never adopted ({versions})")
    # Lockstep refuses it: it needs every sample.
    bad = run.config("LOCKSTEP", dds_extra="imu_best_effort: true")
    r = subprocess.run([os.path.join(BIN, "jointflow-fitter"), "-c", bad], capture_output=True, text=True, timeout=20)
    check(r.returncode == 2 and "dds.imu_best_effort: mode LOCKSTEP needs every IMU sample" in r.stderr,
          f"lockstep + best effort accepted or unclear: {r.stderr!r}")
    print(f"{len(rows)} angles, {missing} IMU samples missing, {unpaired} unpaired, "
          f"versions {sorted(versions, key=int)[-1]}")


def t_two_nodes(run):
    # The gateway on one node, fitter and fusion on another, joined only by a network link (two
    # network namespaces and a veth pair, UDP only, unicast discovery): lockstep output must still
    # equal jointflow-offline bit for bit, and the IMU stream must have crossed the link.
    from netnodes import NetNodes
    nodes = NetNodes("n")
    try:
        nodes.up()
        gw = f'csv {{ path: "{REC}" t_sensor: "thigh" s_sensor: "shank" }}'
        cfg = [run.config("LOCKSTEP", gateway=gw, qos=nodes.profiles(run.path(f"node{i}.xml"), i),
                          profile="jointflow_node", name=f"node{i}.pbtxt") for i in (0, 1)]
        fitter = run.start("fitter", "jointflow-fitter", "-c", cfg[1], "--exit-at-end", prefix=nodes.prefix(1))
        fusion = run.start("fusion", "jointflow-fusion", "-c", cfg[1], "--exit-at-end",
                           "--angles-out", run.path("angles-{joint}.csv"), prefix=nodes.prefix(1))
        fitter.wait_log("ready")
        fusion.wait_log("ready")
        rx0 = nodes.rx_bytes(1)
        gateway = run.start("gateway", "jointflow-gateway", "-c", cfg[0], prefix=nodes.prefix(0))
        for p in (gateway, fitter, fusion):
            check(p.wait_exit(240) == 0, f"{p.name} failed:\n{p.text()[-2000:]}")
        rx = nodes.rx_bytes(1) - rx0
    finally:
        for p in run.procs:
            p.kill()
        nodes.down()
    check_lockstep_joint(run, fitter, fusion, "knee", REC)
    samples = 2 * (len(open(REC).read().splitlines()) - 1)
    check(rx > 100 * samples, f"node B received {rx} bytes over the link for {samples} IMU samples")
    print(f"{samples} IMU samples over the link ({rx / 1e6:.1f} MB received by node B); lockstep output "
          f"equals jointflow-offline")


def rtps_user_data(payload):
    """Number of DATA / DATA_FRAG submessages of user (non-builtin) writers in one RTPS message:
    the samples of jointflow's topics, as opposed to discovery, heartbeats, acknacks and gaps.
    RTPS 2.x: 20-byte header ("RTPS", version, vendor, GUID prefix), then submessages of
    id (1 byte), flags (bit 0: little endian), length (2 bytes); DATA (0x15) and DATA_FRAG (0x16)
    carry extraFlags (2), octetsToInlineQos (2), readerId (4), writerId (4), whose last byte is
    the entity kind: builtin entities have kinds 0xC0-0xFF, user writers 0x02 / 0x03."""
    if len(payload) < 20 or payload[:4] != b"RTPS":
        return 0
    n, i = 0, 20
    while i + 4 <= len(payload):
        sid, flags = payload[i], payload[i + 1]
        length = int.from_bytes(payload[i + 2:i + 4], "little" if flags & 1 else "big")
        body = payload[i + 4:i + 4 + length]
        if sid in (0x15, 0x16) and len(body) >= 12 and body[11] & 0xC0 == 0:
            n += 1
        if length == 0:  # "extends to the end of the message"
            break
        i += 4 + length
    return n


class LoopbackSniffer(threading.Thread):
    """Captures the UDP datagrams on the loopback interface to the ports of one DDS domain
    (7400 + 250 d ... +250), counts the user data submessages in them (rtps_user_data) and looks
    for a byte string in them: unencrypted keyed samples carry their key in clear (the joint id of
    every angle, parameter and progress sample; IMU frames carry sensor indices, not ids). Needs root
    (a raw AF_PACKET socket); raises TestSkipped without it."""

    def __init__(self, domain, needle):
        super().__init__(daemon=True)
        self.lo, self.hi = 7400 + 250 * domain, 7400 + 250 * (domain + 1)
        self.needle, self.datagrams, self.hits, self.user_data = needle, 0, 0, 0
        self.done = threading.Event()
        try:
            self.sock = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.ntohs(0x0003))
            self.sock.bind(("lo", 0))
        except (PermissionError, OSError) as e:
            raise TestSkipped(f"cannot capture on loopback here: {e}")
        self.sock.settimeout(0.1)

    def run(self):
        while not self.done.is_set():
            try:
                frame = self.sock.recv(65535)
            except socket.timeout:
                continue
            ip = frame[14:]  # loopback frames carry an Ethernet header
            if len(ip) < 28 or ip[0] >> 4 != 4 or ip[9] != 17:
                continue
            udp = ip[(ip[0] & 15) * 4:]
            dport = int.from_bytes(udp[2:4], "big")
            if self.lo <= dport < self.hi:
                self.datagrams += 1
                self.user_data += rtps_user_data(udp[8:])
                if self.needle in udp[8:]:
                    self.hits += 1

    def stop(self):
        self.done.set()
        self.join()
        self.sock.close()


class ShmScanner(threading.Thread):
    """Reads, ten times a second, the Fast DDS shared-memory data segments (/dev/shm/fastrtps_*, not the
    port rings) that appeared after it was made and looks for a byte string in them: with the shm
    transport the samples sit there in the sender's segment. `segments` = how many were seen."""

    def __init__(self, needle):
        super().__init__(daemon=True)
        self.needle, self.hits, self.seen = needle, 0, set()
        self.before = set(self.data_segments())
        # Fast DDS data-sharing pools (fast_datasharing_*): dds.data_sharing is off by default, so
        # none may appear (Fast DDS 2.9 would otherwise use them for the bounded IMU frames).
        self.datasharing_before, self.datasharing = set(self.datasharing_segments()), set()
        self.done = threading.Event()

    @staticmethod
    def data_segments():
        return [f for f in glob.glob("/dev/shm/fastrtps_*") if not os.path.basename(f).startswith("fastrtps_port")
                and not f.endswith("_el")]

    @staticmethod
    def datasharing_segments():
        return [f for f in glob.glob("/dev/shm/fast_datasharing_*") if not f.endswith("_el")]

    def run(self):
        # At once, then every 0.1 s: a lockstep run on an idle machine lasts ~0.45 s, and the
        # segments go with their processes (a first look after 0.5 s saw none on a CI machine).
        while True:
            for f in set(self.data_segments()) - self.before:
                self.seen.add(f)
                try:
                    with open(f, "rb") as fh:
                        self.hits += fh.read().count(self.needle)
                except OSError:
                    pass  # removed meanwhile
            self.datasharing |= set(self.datasharing_segments()) - self.datasharing_before
            if self.done.wait(0.1):
                return

    def stop(self):
        self.done.set()
        self.join()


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
        before_gateway=lambda: recorders["granted"].wait_log(r"jointflow/angle: 1 publisher", 30))
    check("DDS Security on" in fusion.text(), "fusion did not report DDS Security")
    time.sleep(1.0)  # the granted recorder may still be taking the last angles
    counts = {}
    for name, r in recorders.items():
        check(r.stop(20) == 0, f"recorder {name} failed:\n{r.text()[-2000:]}")
        m = re.search(r"jointflow/angle: (\d+) received", r.text())
        counts[name] = int(m.group(1)) if m else -1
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


def t_bad_input(run):
    exe = os.path.join(BIN, "jointflow-fitter")
    r = subprocess.run([exe, "--help"], capture_output=True, text=True, timeout=20)
    check(r.returncode == 0 and "--config" in r.stdout, "--help failed")
    r = subprocess.run([exe, "--no-such-option"], capture_output=True, text=True, timeout=20)
    check(r.returncode != 0, "bad option accepted")
    bad = run.path("bad.pbtxt")
    open(bad, "w").write('sensor { id: "a" }\nsensor { id: "b" }\njoint { id: "k" proximal: "a"\n  distal: "c" }\n')
    for exe_name in ("jointflow-gateway", "jointflow-fitter", "jointflow-fusion"):
        r = subprocess.run([os.path.join(BIN, exe_name), "-c", bad], capture_output=True, text=True, timeout=20)
        check(r.returncode == 2, f"{exe_name}: exit {r.returncode} on a bad config")
        check(f"{bad}:4:3: joint[0].distal: unknown sensor 'c'" in r.stderr, f"{exe_name}: message {r.stderr!r}")
    # A fusion constant out of range: the core's range, reported at the field's own position.
    open(bad, "w").write('sensor { id: "a" }\nsensor { id: "b" }\njoint { id: "k" proximal: "a" distal: "b" }\n'
                         'fusion {\n  acc_smoothing_s: 9\n}\n')
    r = subprocess.run([os.path.join(BIN, "jointflow-fusion"), "-c", bad], capture_output=True, text=True, timeout=20)
    check(r.returncode == 2 and f"{bad}:5:3: fusion.acc_smoothing_s must be in [0, 5] s (got 9)" in r.stderr,
          f"fusion config range message {r.stderr!r}")
    # dds.security: a missing file is named with its line and field; a block without a required
    # field names the block.
    open(bad, "w").write('sensor { id: "a" }\nsensor { id: "b" }\njoint { id: "k" proximal: "a" distal: "b" }\n'
                         'dds { security {\n  identity_ca: "nope/ca.pem"\n} }\n')
    r = subprocess.run([exe, "-c", bad], capture_output=True, text=True, timeout=20)
    check(r.returncode == 2 and f"{bad}:4:7: dds.security.identity_certificate: required when dds.security is set"
          in r.stderr, f"security config message {r.stderr!r}")
    open(bad, "w").write('sensor { id: "a" }\nsensor { id: "b" }\njoint { id: "k" proximal: "a" distal: "b" }\n'
                         'dds { security {\n  identity_ca: "nope/ca.pem" identity_certificate: "c" private_key: "k"\n'
                         '  governance: "g" permissions: "p" } }\n')
    r = subprocess.run([exe, "-c", bad], capture_output=True, text=True, timeout=20)
    check(r.returncode == 2 and f"{bad}:5:3: dds.security.identity_ca: no such file '{run.path('nope/ca.pem')}'"
          in r.stderr, f"security file message {r.stderr!r}")
    open(bad, "w").write('sensor { id: "a" }\nsensor { idd: "b" }\n')
    r = subprocess.run([exe, "-c", bad], capture_output=True, text=True, timeout=20)
    check(r.returncode == 2 and f"{bad}:2:" in r.stderr and "idd" in r.stderr, f"syntax error message {r.stderr!r}")


def t_fast_replay_shutdown(run):
    # Live mode, 8 sensors x 1 kHz replayed as fast as possible into a fitter and a fusion that are
    # kept slow by pausing them (SIGSTOP 40 ms / SIGCONT 20 ms): they stay matched, fall far behind
    # and keep asking for repairs, so the gateway's reliable writer still holds thousands of
    # unacknowledged samples when its stream ends. It must still exit promptly and cleanly (this
    # once took minutes: see DdsNode::~DdsNode), and the readers must stop cleanly afterwards.
    # (The first version overloaded the CPU instead; under that load Fast DDS 2.9 once aborted the
    # fitter on an internal assertion in PDP::check_remote_participant_liveliness, a race in the
    # library. Readers that are merely stopped do not reproduce the hang: the repair traffic does.)
    sim_csv = run.path("sim.csv")
    r = subprocess.run([os.path.join(BIN, "jointflow-sim"), "--out", sim_csv, "--duration", "10", "--rate", "1000"],
                       capture_output=True, text=True, timeout=120)
    check(r.returncode == 0, f"jointflow-sim failed: {r.stderr}")
    sensors = [f"{k}{j}" for j in range(4) for k in ("p", "d")]
    joints = [(f"j{j}", f"p{j}", f"d{j}") for j in range(4)]
    gw = "rate: 0 " + " ".join(f'csv {{ path: "{sim_csv}" t_sensor: "p{j}" s_sensor: "d{j}" }}' for j in range(4))
    cfg = run.config("LIVE", sensors=sensors, joints=joints, gateway="source: SOURCE_CSV " + gw)
    fitter = run.start("fitter", "jointflow-fitter", "-c", cfg)
    fusion = run.start("fusion", "jointflow-fusion", "-c", cfg)
    fitter.wait_log("ready")
    fusion.wait_log("ready")
    gateway = run.start("gateway", "jointflow-gateway", "-c", cfg, "--wait-readers", "2", "--log-level", "info")
    gateway.wait_log(r"replaying 10000 rows", 30)
    done = threading.Event()

    def throttle():
        while not done.is_set():
            for p in (fitter, fusion):
                p.p.send_signal(signal.SIGSTOP)
            done.wait(0.04)
            for p in (fitter, fusion):
                p.p.send_signal(signal.SIGCONT)
            done.wait(0.02)

    th = threading.Thread(target=throttle, daemon=True)
    th.start()
    try:
        gateway.wait_log(r"published 80000 samples", 90)
        gateway.wait_log("shutting down", 30)
        t0 = time.time()
        check(gateway.wait_exit(20) == 0, "gateway failed")
        dt_gw = time.time() - t0
    finally:
        done.set()
        th.join()
        for p in (fitter, fusion):
            p.p.send_signal(signal.SIGCONT)
    t1 = time.time()
    check(fitter.stop(20) == 0 and fusion.stop(20) == 0, "fitter/fusion did not stop cleanly on SIGINT")
    print(f"gateway exited {dt_gw:.2f} s after 'shutting down' with its readers throttled; "
          f"fitter+fusion stopped in {time.time() - t1:.2f} s")


TESTS = {
    "lockstep_recording": (t_lockstep_recording, 41),
    "lockstep_simulated": (t_lockstep_simulated, 42),
    "two_joints_shared_sensor": (t_two_joints_shared_sensor, 43),
    "fitter_killed": (t_fitter_killed, 44),
    "late_fusion": (t_late_fusion, 45),
    "udp_emulator": (t_udp_emulator, 46),
    "bad_input": (t_bad_input, 47),
    "fast_replay_shutdown": (t_fast_replay_shutdown, 48),
    "live_best_effort": (t_live_best_effort, 49),
    "two_nodes": (t_two_nodes, 50),
    "security": (t_security, 51),
    "lockstep_batch_ticks": (t_lockstep_batch_ticks, 211),
    "lockstep_per_reading": (t_lockstep_per_reading, 212),
}

if __name__ == "__main__":
    sys.exit(main(TESTS))
