#!/usr/bin/env python3
"""A sensor that stops sending, unknown UDP sensor ids and UDP data before the pipeline is ready
(issue 9, section 2). The test itself is the IMU board: it sends ImuPackets (idl/imu_packet.proto,
encoded here by hand) to a live UDP gateway, in real time at 100 Hz, two readings per datagram.
    test_sensor_lost.py sensor_lost       # domain 180
    test_sensor_lost.py udp_ids_ready     # domain 181
Env: JF_BIN_DIR, JF_SOURCE_DIR."""
import json
import math
import os
import re
import socket
import sys
import threading
import time
import urllib.request

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import imu_packets  # noqa: E402
from harness import check, main, read_angles  # noqa: E402
from imu_packets import free_udp_port, packet  # noqa: E402

RATE_HZ = 100
PER_DATAGRAM = 2
LOST_BOUND_MS = 100  # the target; what is measured is printed (and bounded below)


def reading(seq, t, gyro, acc):
    """A reading at time t (s): timestamp_ns and time_s both from t."""
    return imu_packets.reading(seq, int(round(t * 1e9)), gyro, acc, time_s=t)


def motion(t):
    """A hinge bending at 0.5 Hz: gyro about z, gravity with a small motion term."""
    w = 1.5 * math.sin(2 * math.pi * 0.5 * t)
    return (0.05, -0.02, w), (0.3 * w, 9.81, 0.1)


class Board:
    """Both sensors of the knee, in real time from t = 1 s (source clock = timestamp_ns)."""

    def __init__(self, port):
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.addr = ("127.0.0.1", port)
        self.seq = {"thigh": 0, "shank": 0}
        self.last_sent_t = {}

    def send_span(self, seconds, silent=(), t0=None):
        """Sends `seconds` of data at RATE_HZ in real time; sensors in `silent` send nothing.
        Returns (wall time.monotonic() of the first and of the last datagram sent)."""
        n = int(round(seconds * RATE_HZ))
        start = time.monotonic()
        first = last = None
        k = 0
        while k < n:
            due = start + k / RATE_HZ
            now = time.monotonic()
            if due > now:
                time.sleep(due - now)
            batch = range(k, min(k + PER_DATAGRAM, n))
            for s in ("thigh", "shank"):
                if s in silent:
                    continue
                rs = []
                for i in batch:
                    t = self.t0 + i / RATE_HZ
                    g, a = motion(t)
                    rs.append(reading(self.seq[s], t, g, a))
                    self.seq[s] += 1
                    self.last_sent_t[s] = t
                self.sock.sendto(packet(s, rs), self.addr)
            last = time.monotonic()
            first = first if first is not None else last
            k += PER_DATAGRAM
        self.t0 += n / RATE_HZ
        return first, last

    t0 = 1.0


def log_monotonic(proc, pattern, timeout=10.0):
    """CLOCK_MONOTONIC (s) at which a line matching `pattern` appeared in proc's log, polled every
    2 ms: the wall time the operator sees it (spdlog writes each line as it is logged)."""
    end = time.monotonic() + timeout
    rx = re.compile(pattern)
    while time.monotonic() < end:
        if rx.search(proc.text()):
            return time.monotonic()
        time.sleep(0.002)
    return None


def t_sensor_lost(run):
    port = free_udp_port()
    cfg = run.config("LIVE", gateway=f'source: SOURCE_UDP udp {{ bind_address: "127.0.0.1" port: {port} }}')
    angles = run.path("angles.csv")
    fusion = run.start("fusion", "jointflow-fusion", "-c", cfg, "--angles-out", angles)
    monitor = run.start("monitor", "jointflow-monitor", "-c", cfg, "--csv", run.path("monitor.csv"),
                        "--refresh", "0.05", "--no-table")
    portfile = run.path("webview.port")
    webview = run.start("webview", "jointflow-webview", "-c", cfg, "--port", "0", "--port-file", portfile,
                        "--batch-ms", "20")
    gateway = run.start("gateway", "jointflow-gateway", "-c", cfg)  # the fusion is the one IMU reader
    fusion.wait_log("ready")
    gateway.wait_log("listening for IMU packets")
    webview.wait_log("listening on http")
    board = Board(port)
    # Warm up until the pipeline is ready (the fusion's reader matched), then the measured run.
    deadline = time.time() + 30
    while "pipeline ready" not in gateway.text():
        check(time.time() < deadline, "the gateway never saw the fusion's reader")
        board.send_span(0.2)
    board.send_span(3.0)
    check("[sensor-lost]" not in fusion.text(), "sensor_lost while both sensors were sending at 100 Hz:\n" +
          fusion.text()[-1500:])
    # thigh stops; shank goes on for 1.5 s. The fusion must say so within 100 ms.
    stop_t = board.last_sent_t["thigh"]  # the last thigh reading, just sent
    stop_wall = time.monotonic()
    seen = {}

    def watch():
        seen["wall"] = log_monotonic(fusion, r"\[sensor-lost\] joint=knee sensors=thigh:", 1.0)
        time.sleep(0.4)  # then, still during the loss, what the web view and the monitor show
        with open(portfile) as f:
            wport = int(f.read().strip())
        status = json.load(urllib.request.urlopen(f"http://127.0.0.1:{wport}/status", timeout=5))
        seen["webview"] = [j for j in status["joints"] if j["id"] == "knee"][0]
        with open(run.path("monitor.csv")) as f:
            seen["monitor"] = f.read()

    watcher = threading.Thread(target=watch)
    watcher.start()
    board.send_span(1.5, silent=("thigh",))  # shank goes on alone for 1.5 s
    watcher.join()
    check(seen.get("wall") is not None, "the fusion never logged [sensor-lost] for thigh:\n" + fusion.text()[-2000:])
    wall_ms = (seen["wall"] - stop_wall) * 1000.0
    knee = seen.get("webview", {})
    check(knee.get("status") == "sensor_lost" and knee.get("lost") == "thigh", f"web view /status: {knee}")
    check("SENSOR_LOST:thigh" in seen.get("monitor", ""), "the monitor's CSV never showed SENSOR_LOST:thigh")
    # thigh comes back: angles again, the status clears.
    back_t = board.t0
    board.send_span(2.0)
    check(log_monotonic(fusion, r"every sensor heard again", 5.0) is not None, "the fusion never said thigh was back")
    gateway.stop()
    check(fusion.stop() == 0, "fusion failed")
    check(monitor.stop() == 0 and webview.stop() == 0, "monitor/web view failed")
    rows = read_angles(angles, status_rows=True)[1:]
    # When the test stops sending at the end, both sensors are lost (rightly): that tail is not
    # part of the measurement.
    last_angle = max(i for i, r in enumerate(rows) if not r[5].startswith("sensor_lost"))
    rows = rows[:last_angle + 1]
    lost = [i for i, r in enumerate(rows) if r[5].startswith("sensor_lost")]
    check(lost, "no sensor_lost row in the angle CSV")
    check(all(rows[i][5] == "sensor_lost:thigh" for i in lost), f"lost rows: {set(rows[i][5] for i in lost)}")
    check(all(rows[i][1] == "nan" for i in lost), "a sensor_lost row carries an angle")
    first = float(rows[lost[0]][0])
    stream_ms = (first - stop_t) * 1000.0
    # Status samples every 100 ms while lost: about 1.5 s / 0.1 s of them.
    check(10 <= len(lost) <= 17, f"{len(lost)} status rows for a 1.5 s loss (one per 100 ms expected)")
    after = [r for r in rows[lost[-1] + 1:]]
    check(len(after) > 150, f"only {len(after)} angles after thigh came back")
    check(all(not r[5].startswith("sensor_lost") for r in after), "still sensor_lost after thigh came back")
    # The first rows after the loss are the two angles held back before it (the gyro derivative's
    # 2-sample look-ahead), released by the first new pair; then the angles from the return on.
    resumed = [r for r in after if float(r[0]) >= back_t - 1e-6]
    check(resumed, "no angle from after thigh's return")
    back_ms = (float(resumed[0][0]) - back_t) * 1000.0
    check(0 <= back_ms <= 100, f"first angle after the return at +{back_ms:.0f} ms of stream time")
    before = rows[:lost[0]]
    check(before and all(not r[5].startswith("sensor_lost") for r in before), "sensor_lost before the stop")
    print(f"sensor_lost: thigh stopped at t={stop_t:.3f} s; first status row at t={first:.3f} s "
          f"(+{stream_ms:.0f} ms of stream time), logged +{wall_ms:.0f} ms wall; {len(lost)} status rows; "
          f"first angle after the return +{back_ms:.0f} ms")
    # Measured 70 ms of stream time and 64 ms wall, 3 runs, no spread (threshold 60 ms + the 10 ms
    # check period + the 20 ms datagram spacing), load ~15 on 2 cores: bound at the issue's
    # 100 ms, 30 ms above the measurement.
    check(stream_ms <= LOST_BOUND_MS, f"sensor_lost {stream_ms:.0f} ms of stream time after the stop")
    check(wall_ms <= LOST_BOUND_MS, f"sensor_lost logged {wall_ms:.0f} ms after the stop")


def t_udp_ids_ready(run):
    port = free_udp_port()
    cfg = run.config("LIVE", gateway=f'source: SOURCE_UDP udp {{ bind_address: "127.0.0.1" port: {port} }}')
    gateway = run.start("gateway", "jointflow-gateway", "-c", cfg)
    gateway.wait_log("ready|listening for IMU packets")
    board = Board(port)
    # No reader yet: everything is lost before ready, and counted per sensor.
    board.send_span(0.5)
    sent_before = dict(board.seq)
    time.sleep(0.2)
    # Unknown ids: 5 x "hip", 20 x an id that is not UTF-8 (protobuf used to log an ERROR for each).
    sock = board.sock
    for _ in range(5):
        sock.sendto(packet("hip", [reading(0, 1.0, (0, 0, 0), (0, 0, 9.81))]), board.addr)
    bad = b"th\xff\xfegh"
    for _ in range(20):
        sock.sendto(packet(bad, [reading(0, 1.0, (0, 0, 0), (0, 0, 9.81))]), board.addr)
    fusion = run.start("fusion", "jointflow-fusion", "-c", cfg, "--angles-out", run.path("angles.csv"))
    fusion.wait_log("ready")
    deadline = time.time() + 30
    while "pipeline ready" not in gateway.text():
        check(time.time() < deadline, "the gateway never saw the fusion's reader")
        board.send_span(0.1)
    board.send_span(1.0)
    time.sleep(0.3)
    check(gateway.stop() == 0, "gateway failed")
    check(fusion.stop() == 0, "fusion failed")
    log = gateway.text()
    lost = gateway.summary("udp-lost-before-ready")
    lost_total, lost_shank, lost_thigh = lost["readings"], lost.get("shank"), lost.get("thigh")
    check(lost_thigh is not None and lost_shank is not None and lost_thigh >= sent_before["thigh"]
          and lost_shank >= sent_before["shank"],
          f"lost before ready: {lost}; sent before any reader: {sent_before}")
    check(lost_total == lost_thigh + lost_shank, f"total != sum: {lost}")
    st = gateway.summary("udp-stats")
    readings, malformed, published = st["readings"], st["malformed"], st["published"]
    check(readings == board.seq["thigh"] + board.seq["shank"], f"gateway decoded {readings}, sent {board.seq}")
    check(published + lost_total == readings, f"published {published} + lost {lost_total} != {readings} readings")
    check(malformed == 25, f"malformed={malformed}, expected the 25 unknown-id datagrams")
    names = re.findall(r"datagrams from unknown sensor id '([^']*)'", log)
    check(names == ["hip", "th\\xff\\xfegh"], f"unknown ids named: {names} (each once expected)")
    check(re.search(re.escape("[udp-unknown-sensors] datagrams=25 'hip'=5 'th\\xff\\xfegh'=20"), log) is not None,
          "no exit count of the unknown ids:\n" + "\n".join(l for l in log.splitlines() if "unknown" in l))
    check("UTF-8" not in log, "protobuf logged invalid UTF-8 errors:\n" + log[-1500:])
    rows = read_angles(run.path("angles.csv"))[1:]
    print(f"udp: {lost_total} readings lost before ready (thigh {lost_thigh}, shank {lost_shank}; "
          f"{sum(sent_before.values())} sent before any reader), {published} published, {len(rows)} angles; "
          f"unknown ids named once each: {names}")


TESTS = {
    "sensor_lost": (t_sensor_lost, 180),
    "udp_ids_ready": (t_udp_ids_ready, 181),
}

if __name__ == "__main__":
    sys.exit(main(TESTS))
