#!/usr/bin/env python3
"""jointflow-foxglove end to end: a lockstep pipeline (real gateway, fitter, fusion on DDS domain
170) runs a bundled recording while the bridge forwards it to the reference Foxglove WebSocket
client (@foxglove/ws-protocol, from npm). Lockstep, because there the angle and IMU writers are
flow-controlled: a reader that has matched them loses nothing (live mode's KEEP_LAST writers drop
for a slow reader by design, and this machine is shared). Every angle the client decodes with the advertised
schema must equal the fusion's own --angles-out row bit for bit, and every IMU sample the CSV's.
    foxglove_it.py SOURCE_DIR DEPS_DIR
Env: JF_BIN_DIR. Exit 77 (skip) only when the npm registry cannot be reached."""
import filecmp
import json
import math
import os
import shutil
import signal
import struct
import subprocess
import sys
import time

SRC_DIR, DEPS = sys.argv[1], sys.argv[2]
sys.path.insert(0, os.path.join(SRC_DIR, "tests", "integration"))
from harness import DATA, TestFailure, TestSkipped, check, main, read_angles  # noqa: E402

HERE = os.path.join(SRC_DIR, "tests", "foxglove")
REC = os.path.join(DATA, "openaxes_circle-100.csv")
ANGLE_STATUS = {0: "initialising", 1: "tracking", 2: "held", 3: "slip_recovery", 4: "stale"}


def install_deps():
    lock = os.path.join(HERE, "package-lock.json")
    done = os.path.join(DEPS, "node_modules", "@foxglove", "ws-protocol", "package.json")
    if os.path.exists(done) and filecmp.cmp(lock, os.path.join(DEPS, "package-lock.json"), shallow=False):
        return
    os.makedirs(DEPS, exist_ok=True)
    shutil.copy(os.path.join(HERE, "package.json"), DEPS)
    shutil.copy(lock, DEPS)
    log = os.path.join(DEPS, "npm.log")
    with open(log, "w") as f:
        r = subprocess.run(["npm", "ci", "--prefix", DEPS, "--no-audit", "--no-fund", "--ignore-scripts"],
                           stdout=f, stderr=subprocess.STDOUT, timeout=300)
    if r.returncode != 0:
        if subprocess.run(["npm", "ping"], capture_output=True, timeout=30).returncode != 0:
            raise TestSkipped(f"the npm registry cannot be reached, @foxglove/ws-protocol not installed ({log})")
        raise TestFailure("npm ci failed although the registry answers:\n" + open(log).read())


def bits(x):
    x = float(x)
    return "nan" if x != x else struct.unpack("<Q", struct.pack("<d", x))[0]


def rad_to_deg(rad):
    # As core/src/io/float_format.cpp: rad * (180.0 / pi), pi the same double as math.pi.
    return float(rad) * (180.0 / math.pi)


def wait_output(proc, path, text, timeout):
    end = time.time() + timeout
    while time.time() < end:
        if text in open(path).read():
            return
        if proc.poll() is not None:
            raise TestFailure(f"client exited ({proc.returncode}) before '{text}':\n{open(path).read()}")
        time.sleep(0.05)
    raise TestFailure(f"client: no '{text}' within {timeout} s:\n{open(path).read()}")


def t_lockstep_angles_equal_fusion(run):
    install_deps()
    rows_in = read_angles(REC)
    header, data = rows_in[0], rows_in[1:]
    n = len(data)
    # The gateway's wait for its consumers includes the time they are held below (SIGSTOP) until
    # the bridge has matched the gateway's IMU writer: give it room on a loaded machine.
    cfg = run.config("LOCKSTEP", gateway=f'csv {{ path: "{REC}" t_sensor: "thigh" s_sensor: "shank" }}',
                     extra="lockstep { consumers_wait_ms: 120000 }\n")
    bridge = run.start("foxglove", "jointflow-foxglove", "-c", cfg, "--port", "0", "--queue", "1000000")
    port = int(bridge.wait_log(r"listening on ws://127\.0\.0\.1:(\d+)", 30).group(1))
    out_json = run.path("client.json")
    client_log = run.path("client.log")
    with open(client_log, "w") as f:
        client = subprocess.Popen(["node", os.path.join(HERE, "bridge_client.cjs"), DEPS, f"ws://127.0.0.1:{port}",
                                   out_json, str(n)], stdout=f, stderr=subprocess.STDOUT)
    try:
        wait_output(client, client_log, "subscribed 4", 30)
        fitter = run.start("fitter", "jointflow-fitter", "-c", cfg, "--exit-at-end")
        fusion = run.start("fusion", "jointflow-fusion", "-c", cfg, "--exit-at-end", "--angles-out",
                           run.path("angles-{joint}.csv"))
        fitter.wait_log("ready")
        fusion.wait_log("ready")
        # The bridge has matched the services' writers (the fusion writes AngleFrames, the default
        # dds.angle_layout; the bridge unpacks them into the jointflow/angle channel).
        for topic in ("angle_frame", "params", "boundary"):
            bridge.wait_log(rf"jointflow/{topic}: 1 publisher", 30)
        # The gateway's IMU writer appears only when the gateway starts, and in lockstep it waits
        # for its consumers, not for the bridge. So that the bridge has matched it before the first
        # sample, the consumers are held (SIGSTOP: the gateway cannot discover them) until it has.
        for p in (fitter, fusion):
            p.p.send_signal(signal.SIGSTOP)
        try:
            gateway = run.start("gateway", "jointflow-gateway", "-c", cfg)
            bridge.wait_log(r"jointflow/imu_frame: 1 publisher", 30)  # the gateway's frames
            # That is the bridge's reader side; the gateway's writer learns of the reader in its own
            # endpoint discovery, a moment later (without this pause 1 run in ~10 lost the first
            # 52 samples). The gateway cannot start while its consumers are held, so it costs nothing.
            time.sleep(1.0)
        finally:
            for p in (fitter, fusion):
                p.p.send_signal(signal.SIGCONT)
        for p in (gateway, fitter, fusion):
            check(p.wait_exit(240) == 0, f"{p.name} failed:\n{p.text()[-2000:]}")
        rc = client.wait(timeout=60)
        check(rc == 0, f"client failed ({rc}):\n{open(client_log).read()[-3000:]}")
    finally:
        if client.poll() is None:
            client.kill()
            client.wait()
    check(bridge.stop() == 0, "bridge did not exit cleanly")
    m = bridge.wait_log(r"stopping: (\d+) DDS samples received, (\d+) messages queued to clients, (\d+) dropped")
    check(m.group(3) == "0", f"the bridge dropped {m.group(3)} messages with a 1,000,000-message queue")

    got = json.load(open(out_json))
    check(got["refused"] == "400", f"a client without the subprotocol got {got['refused']}, expected HTTP 400")
    check(got["garbageStatus"]["level"] == 2 and "invalid message" in got["garbageStatus"]["message"],
          f"malformed request: {got['garbageStatus']}")
    check(got["serverInfo"]["name"] == "jointflow-foxglove", f"serverInfo {got['serverInfo']}")
    topics = sorted(c["topic"] for c in got["channels"])
    check(topics == ["jointflow/angle", "jointflow/boundary", "jointflow/imu", "jointflow/params"], f"channels {topics}")
    schema = {c["topic"]: c["schemaName"] for c in got["channels"]}
    check(schema["jointflow/angle"] == "jointflow.recording.JointAngle", f"schemas {schema}")

    # Angles: every one, in order, equal to the fusion's own CSV (degrees, %.17g) bit for bit.
    fused = read_angles(run.path("angles-knee.csv"))[1:]
    angles = got["received"]["jointflow/angle"]
    check(len(fused) == n, f"fusion wrote {len(fused)} angles for {n} rows")
    check(len(angles) == n, f"client received {len(angles)} angles, expected {n}")
    for i, (a, row) in enumerate(zip(angles, fused)):
        check(a["joint_id"] == "knee" and int(a["index"]) == i, f"angle {i}: joint {a['joint_id']} index {a['index']}")
        check(bits(a["time_s"]) == bits(row[0]), f"angle {i}: time_s {a['time_s']!r} != {row[0]}")
        for key, col in (("angle", 1), ("angle_gyro", 2), ("angle_acc", 3)):
            check(key in a, f"angle {i}: no field {key}")
            v = float("nan") if a[key] == "NaN" else a[key]
            check(bits(rad_to_deg(v)) == bits(row[col]), f"angle {i} {key}: {rad_to_deg(v)!r} deg != CSV {row[col]}")
        check(str(a["params_version"]) == row[4], f"angle {i}: params_version {a['params_version']} != {row[4]}")
        check(ANGLE_STATUS[a["status"]] == row[5], f"angle {i}: status {a['status']} != {row[5]}")
    check(len({r[4] for r in fused}) > 2, "the parameters never changed: the comparison would say little")

    # IMU samples: both sensors, every row, values equal to the CSV's.
    imu = got["received"]["jointflow/imu"]
    by_sensor = {"thigh": [], "shank": []}
    for s in imu:
        if int(s.get("flags", 0)) & 4:  # end-of-stream marker
            continue
        by_sensor[s["sensor_id"]].append(s)
    col = {name: i for i, name in enumerate(header)}
    # IMU samples: both sensors, every row, contiguous seq, each equal to its CSV row.
    for sensor, seg in (("thigh", "t"), ("shank", "s")):
        got_s = by_sensor[sensor]
        check(got_s, f"{sensor}: no IMU sample received")
        seqs = [int(x["seq"]) for x in got_s]
        check(seqs == list(range(seqs[0], seqs[0] + len(seqs))), f"{sensor}: IMU seq not contiguous")
        first_row = n - len(got_s)
        check(first_row == 0, f"{sensor}: {len(got_s)} IMU samples received for {n} rows")
        for j, x in enumerate(got_s):
            i = first_row + j
            check(bits(x["time_s"]) == bits(data[i][col["t"]]), f"{sensor} row {i}: time_s")
            for k, axis in enumerate("xyz"):
                check(bits(x["gyro"][k]) == bits(data[i][col[f"gyr_{seg}_{axis}"]]), f"{sensor} gyro row {i}")
                check(bits(x["accel"][k]) == bits(data[i][col[f"acc_{seg}_{axis}"]]), f"{sensor} accel row {i}")
    # Parameters: one boundary message per check block (check_s = 0.25 s: 31 samples of this 125 Hz
    # recording); the params topic ends on the last version.
    grid = 31
    boundaries = [b for b in got["received"]["jointflow/boundary"] if not b.get("end_of_stream")]
    check([int(b["boundary_index"]) for b in boundaries] == list(range(n // grid)),
          f"{len(boundaries)} boundaries received, expected 0..{n // grid - 1}")
    params = got["received"]["jointflow/params"]
    check(params and str(params[-1]["version"]) == fused[-1][4],
          f"last params version {params[-1]['version'] if params else None} != last angle's {fused[-1][4]}")
    stamps = [int(t) for t in got["timestamps"]["jointflow/angle"]]
    check(all(t > 0 for t in stamps), "messageData timestamps must be set")
    print(f"{n} angles, {len(imu)} IMU messages per sensor: {n}, {len(boundaries)} boundaries, "
          f"{len(params)} params: all equal")


if __name__ == "__main__":
    sys.argv = [sys.argv[0], "lockstep_angles_equal_fusion"]
    sys.exit(main({"lockstep_angles_equal_fusion": (t_lockstep_angles_equal_fusion, 170)}))
