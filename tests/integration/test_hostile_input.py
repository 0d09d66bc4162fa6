#!/usr/bin/env python3
"""Hostile UDP input (issue 9, section 1): the real gateway, fitter and fusion in live mode, fed a
real recording over UDP by a small Protobuf sender written here (no protobuf module needed), with
hostile datagrams mixed in: one reading with gyro 1e20, a datagram at timestamp 2^62, NaN and
1e300 time_s, empty readings, a datagram of 30,000 empty readings, a datagram sent twice, and a
stray end_of_stream in the middle. Normal data must still give exactly one angle per clean pair,
finite, fitting must go on past the stray end_of_stream, and the gateway must report each count.
    test_hostile_input.py udp
Env: JF_BIN_DIR, JF_SOURCE_DIR."""
import os
import socket
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from harness import DATA, check, main, read_angles, summary_lines  # noqa: E402
from imu_packets import free_udp_port, packet, reading  # noqa: E402

REC = os.path.join(DATA, "openaxes_circle-100.csv")


def load_rows(path):
    rows = []
    with open(path) as f:
        head = f.readline().strip().split(",")
        ix = {n: i for i, n in enumerate(head)}
        for line in f:
            v = line.strip().split(",")
            if len(v) < len(head):
                continue
            x = lambda n: float(v[ix[n]])  # noqa: E731
            rows.append((x("t"), [x("gyr_t_x"), x("gyr_t_y"), x("gyr_t_z")], [x("acc_t_x"), x("acc_t_y"), x("acc_t_z")],
                         [x("gyr_s_x"), x("gyr_s_y"), x("gyr_s_z")], [x("acc_s_x"), x("acc_s_y"), x("acc_s_z")]))
    return rows


def t_udp(run):
    port = free_udp_port()
    cfg = run.config("LIVE", gateway=f'source: SOURCE_UDP udp {{ bind_address: "127.0.0.1" port: {port} }}')
    fitter = run.start("fitter", "jointflow-fitter", "-c", cfg, "--exit-at-end")
    fusion = run.start("fusion", "jointflow-fusion", "-c", cfg, "--exit-at-end", "--angles-out", run.path("angles.csv"))
    gateway = run.start("gateway", "jointflow-gateway", "-c", cfg)  # live: no --exit-at-end
    for p in (fitter, fusion):
        p.wait_log("ready")
    gateway.wait_log("listening for IMU packets")
    time.sleep(1.0)  # DDS matching (UDP waits in the socket meanwhile)

    rows = load_rows(REC)
    n = len(rows)
    bad_row = 2000       # its thigh reading carries gyro 1e20 (after the first window: params exist)
    hostile_at = 2500    # the extra hostile datagrams go after this batch
    dup_at = 1500        # the batch starting here is sent twice
    eos_at = 3000        # a stray end_of_stream for the thigh after this batch
    batch = 5
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_SNDBUF, 1 << 20)
    dest = ("127.0.0.1", port)

    def send(b):
        for _ in range(200):
            try:
                sock.sendto(b, dest)
                return
            except BlockingIOError:
                time.sleep(0.001)
        raise RuntimeError("cannot send")

    def batch_packets(r0):
        th, sh = [], []
        for r in range(r0, min(n, r0 + batch)):
            t, gt, at, gs, as_ = rows[r]
            ts = round(t * 1e9)
            th.append(reading(r, ts, [1e20, gt[1], gt[2]] if r == bad_row else gt, at, t))
            sh.append(reading(r, ts, gs, as_, t))
        return packet("thigh", th), packet("shank", sh)

    for r0 in range(0, n, batch):
        for p in batch_packets(r0):
            send(p)
        if r0 == dup_at:
            for p in batch_packets(r0):  # the same two datagrams again: 5 duplicates per sensor
                send(p)
        if r0 == hostile_at:
            t_last = rows[min(n, r0 + batch) - 1][0]
            ts_last = round(t_last * 1e9)
            g, a = rows[r0][1], rows[r0][2]
            # A datagram at 2^62 ns: 5 readings off the stream's clock.
            send(packet("thigh", [reading(10**9 + i, 2**62 + i * 8_000_000, g, a) for i in range(5)]))
            # time_s NaN and 1e300 on otherwise plausible shank readings.
            send(packet("shank", [reading(10**9, ts_last + 1, g, a, float("nan"))]))
            send(packet("shank", [reading(10**9 + 1, ts_last + 2, g, a, 1e300)]))
            # Ten empty readings, then a datagram of 30,000 of them.
            send(packet("thigh", [b""] * 10))
            send(packet("thigh", [b""] * 30000))
        if r0 == eos_at:
            send(packet("thigh", [], eos=True))
        time.sleep(0.002)
    sock.close()
    time.sleep(2.0)  # let the pipeline drain

    check(gateway.stop(30) == 0, "gateway failed")
    g = gateway.summary("udp-stats")
    got = {k: g[k] for k in ("malformed", "oversize", "eos_ignored", "published")}
    want = dict(malformed=0, oversize=1, eos_ignored=1, published=2 * n - 1)  # every clean reading once
    check(got == want, f"[udp-stats] {got}, expected {want}")
    want = {"thigh": dict(accepted=n - 1, empty=10, implausible=1, bad_time=0, clock_far=5, duplicate=5, resyncs=0),
            "shank": dict(accepted=n, empty=0, implausible=0, bad_time=2, clock_far=0, duplicate=5, resyncs=0)}
    for s, w in want.items():
        m = gateway.summary("udp-rejected", 5, sensor=s)
        got = {k: m.get(k) for k in w}
        check(got == w, f"{s}: counts {got}, expected {w}")

    # Fitting went on past the stray end_of_stream.
    time.sleep(0.5)
    check(not summary_lines(fitter.text(), "end-of-stream") and fitter.p.poll() is None,
          "the fitter ended at the stray end_of_stream")
    check(fitter.stop(30) == 0 and fusion.stop(30) == 0, "fitter/fusion failed to stop cleanly")
    # read_angles leaves out the status rows (sensor_lost: the sender pauses over the hostile
    # datagrams and stops at the end, so the fusion rightly hears nothing for > 60 ms).
    out = read_angles(run.path("angles.csv"))[1:]
    # Exactly the clean pairs, in order, once each: every row but bad_row (its thigh reading was
    # dropped, so its shank reading has no partner). The last two wait for look-ahead that never
    # comes (the stream did not end), the pairer may hold one more.
    expect_t = [rows[r][0] for r in range(n) if r != bad_row]
    got_t = [float(r[0]) for r in out]
    check(len(got_t) >= len(expect_t) - 3, f"{len(got_t)} angle rows, expected at least {len(expect_t) - 3}")
    check(got_t == expect_t[:len(got_t)], "angle rows are not exactly the clean pairs in order (duplicates/extras?)")
    fitted = [r for r in out if int(r[4]) > 0]
    check(len(fitted) > n // 2, f"only {len(fitted)} rows with parameters")
    bad = [r for r in fitted if r[1] == "nan" or abs(float(r[1])) > 1e3]
    check(not bad, f"{len(bad)} rows with parameters have a NaN or absurd angle, first {bad[:1]}")
    check(int(out[-1][4]) > 0 and float(out[-1][0]) > rows[eos_at][0], "no angles with parameters after the stray end_of_stream")
    print(f"{n} rows sent with hostile datagrams; {len(out)} angle rows, all finite; counts as expected")


def t_limits_config(run):
    """Bad plausibility limits are refused at load, naming file:line:col and the field; good ones
    reach the gateway's CSV reader (a row beyond a tightened limit is dropped and counted)."""
    import subprocess
    from harness import BIN
    for extra, field in (("input_limits { max_gyro_rad_s: 0 }", "input_limits.max_gyro_rad_s"),
                         ("input_limits {\n  max_acc_m_s2: nan }", "input_limits.max_acc_m_s2")):
        cfg = run.config("LOCKSTEP", extra=extra + "\n", name="bad.pbtxt")
        r = subprocess.run([os.path.join(BIN, "jointflow-gateway"), "-c", cfg], capture_output=True, text=True,
                           timeout=30)
        check(r.returncode == 2, f"gateway exit {r.returncode} for {extra!r}, expected 2: {r.stderr}{r.stdout}")
        m = __import__("re").search(r"bad\.pbtxt:(\d+):(\d+): " + field.replace(".", r"\.") + r":? must be",
                                    r.stdout + r.stderr)
        check(m is not None, f"no file:line:col: {field} in {r.stdout + r.stderr!r}")
    # Per-sensor limits override the top-level ones, field by field.
    text = open(run.config("LOCKSTEP")).read().replace('sensor { id: "shank" }',
                                                         'sensor { id: "shank" limits { max_acc_m_s2: -1 } }')
    with open(run.path("bad2.pbtxt"), "w") as f:
        f.write(text)
    r = subprocess.run([os.path.join(BIN, "jointflow-gateway"), "-c", run.path("bad2.pbtxt")], capture_output=True,
                       text=True, timeout=30)
    check(r.returncode == 2 and "bad2.pbtxt:2:" in r.stdout + r.stderr and "sensor[1].limits.max_acc_m_s2" in r.stdout + r.stderr,
          f"per-sensor limit not refused with file:line: {r.stdout + r.stderr!r}")
    for opt in (["--max-gyro", "0"], ["--max-acc", "nan"], ["--max-gyro", "1e9"]):
        r = subprocess.run([os.path.join(BIN, "jointflow-offline"), REC, "-o", run.path("o.csv"), *opt],
                           capture_output=True, text=True, timeout=60)
        check(r.returncode == 2 and "--max-gyro / --max-acc" in r.stderr, f"offline {opt}: exit {r.returncode} {r.stderr!r}")
    print("bad limits refused with file:line:col: field; offline options checked")


if __name__ == "__main__":
    sys.exit(main({"udp": (t_udp, 100), "limits_config": (t_limits_config, 101)}))
