#!/usr/bin/env python3
"""Run-time re-zero (issue 13 item 2) with the real executables on loopback: jointflow-ctl zero,
the fusion's answers, record -> lockstep replay of the applied command, jointflow-offline
--rezero-at, and the web view's POST /zero. One test per ctest entry:
    test_rezero.py <test>
Env: JF_BIN_DIR (built executables), JF_SOURCE_DIR (repo). DDS domains 190-199."""
import json
import os
import subprocess
import sys
import time
import urllib.error
import urllib.request

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from harness import BIN, check, main, read_angles, same_file, sim  # noqa: E402

# The simulated walk stands still 15..22 s (sim time); the command goes out once the fusion has
# output past 16.2 s (jointflow-ctl takes 0.5-3 s to discover the fusion here), so its last second (the default --from-last) lies inside the pause.
PAUSE = (15.0, 7.0)
COMMAND_AFTER_T = 16.2
DEG = 5.0
# Measured (seed 11, 100 Hz): command applied at 16.38 s, the outputs from there to the end of the
# pause average 4.987 deg (error 0.013); tests/unit/zero_command_test.cpp measures 5.028 deg (0.028) for
# a command at 18 s on the same walk. The error depends on where the command lands: bound 0.05 deg.
STILL_MEAN_TOL = 0.05


def ctl(cfg, *args, timeout=30):
    r = subprocess.run([os.path.join(BIN, "jointflow-ctl"), "-c", cfg, *args], capture_output=True, text=True,
                       timeout=timeout)
    print(f"jointflow-ctl {' '.join(args)}: exit {r.returncode}: {r.stdout.strip()} {r.stderr.strip()[:300]}")
    return r


def last_time(path):
    """Sample time of the last complete row of a growing angle CSV (None before the first)."""
    try:
        with open(path) as f:
            lines = f.read().split("\n")
    except FileNotFoundError:
        return None
    rows = [ln for ln in lines[1:-1] if ln]  # the last element is "" or a partial row
    return float(rows[-1].split(",")[0]) if rows else None


def wait_sim_time(path, t, timeout=90):
    end = time.time() + timeout
    while time.time() < end:
        lt = last_time(path)
        if lt is not None and lt >= t:
            return lt
        time.sleep(0.05)
    check(False, f"{path}: the fusion did not reach t = {t} s within {timeout} s")


def applied_index(out):
    import re
    m = re.search(r"zero applied at sample (\d+) \(t = ([0-9.]+) s\)", out)
    check(m is not None, f"jointflow-ctl did not report an applied zero: {out!r}")
    return int(m.group(1)), float(m.group(2))


def t_rezero_lockstep(run):
    """Gateway (CSV at real time, lockstep) -> fitter -> fusion, recorded. jointflow-ctl rejects
    hostile commands (exit 1, the reason printed) and usage errors (exit 2), then re-zeros the
    knee to 5 deg in a still pose: from the sample the fusion names, zero = command and the still
    pose reads 5 deg. That output equals jointflow-offline --rezero-at at that sample (and at
    that time) bit for bit, and a lockstep replay of the recording with its applied command too."""
    data = sim(run, "walk.csv", "--duration", "28", "--rate", "100", "--seed", "11", "--pause",
               f"{PAUSE[0]}:{PAUSE[1]}")
    cfg = run.config("LOCKSTEP", gateway=f'rate: 1 csv {{ path: "{data}" t_sensor: "thigh" s_sensor: "shank" }}')
    rec = run.start("rec", "jointflow-record", "-c", cfg, "-o", run.path("live.mcap"))
    rec.wait_log("recording")
    fitter = run.start("fitter", "jointflow-fitter", "-c", cfg, "--exit-at-end")
    fusion = run.start("fusion", "jointflow-fusion", "-c", cfg, "--exit-at-end", "--angles-out",
                       run.path("live-{joint}.csv"))
    fitter.wait_log("ready")
    fusion.wait_log("ready")
    # Usage errors: exit 2 without sending anything.
    for args in (("zero",), ("zero", "--joint", "knee", "--deg", "abc"), ()):
        r = ctl(cfg, *args)
        check(r.returncode == 2, f"jointflow-ctl {args}: exit {r.returncode}, expected 2")
    # Hostile fields: the fusion rejects them with the reason (before any sample: checked on arrival);
    # jointflow-ctl exits 1.
    for args, want in ((("--joint", "ankle"), "unknown joint 'ankle'"),
                       (("--joint", "knee", "--deg", "nan"), "finite angle"),
                       (("--joint", "knee", "--deg", "1e300"), "finite angle"),
                       (("--joint", "knee", "--from-last", "1000"), "last_s must be in (0, 60]"),
                       (("--joint", "knee", "--from-last", "0"), "last_s must be in (0, 60]")):
        r = ctl(cfg, "zero", *args)
        check(r.returncode == 1 and "rejected" in r.stdout and want in r.stdout,
              f"jointflow-ctl zero {args}: exit {r.returncode}, {r.stdout!r}; expected exit 1 with '{want}'")

    # The recorder can discover the gateway only once it runs; lockstep waits for it as well (3 IMU
    # readers), or it may miss the first samples (seen: a recording that began at t = 0.69 s).
    gateway = run.start("gateway", "jointflow-gateway", "-c", cfg, "--wait-readers", "3")
    live = run.path("live-knee.csv")
    wait_sim_time(live, 8.0)  # angles exist (first fit)

    t_seen = wait_sim_time(live, COMMAND_AFTER_T)
    r = ctl(cfg, "zero", "--joint", "knee", "--deg", str(DEG))
    check(r.returncode == 0, f"jointflow-ctl zero: exit {r.returncode}: {r.stdout} {r.stderr}")
    n, t_applied = applied_index(r.stdout)
    print(f"re-zero applied at sample {n}, t = {t_applied} s (fusion at t = {t_seen} s when asked)")
    check(PAUSE[0] + 1.0 <= t_applied < PAUSE[0] + PAUSE[1], f"applied at t = {t_applied}, outside the still pose")
    for p in (gateway, fitter, fusion):
        check(p.wait_exit(120) == 0, f"{p.name} failed:\n{p.text()[-2000:]}")
    totals = fusion.summary("commands")
    check(totals == dict(received=6, applied=1, rejected=5), f"fusion's command totals: {totals}")
    time.sleep(1)
    check(rec.stop() == 0, "recorder exit")

    rows = read_angles(live)
    check("zero" in rows[0], f"header {rows[0]}")
    zc = rows[0].index("zero")  # the column by name (sigma_deg follows it)
    data_rows = rows[1:]
    check(float(data_rows[n][0]) == t_applied, f"row {n} has t = {data_rows[n][0]}, the fusion said {t_applied}")
    zeros_before = {r[zc] for r in data_rows[:n]}
    zeros_after = {r[zc] for r in data_rows[n:]}
    check(zeros_before == {"uncalibrated"} and zeros_after == {"command"},
          f"zero column: {zeros_before} before sample {n}, {zeros_after} from it")
    still = [float(r[1]) for r in data_rows[n:] if float(r[0]) < PAUSE[0] + PAUSE[1]]
    mean = sum(still) / len(still)
    print(f"still pose after the re-zero: mean {mean:.4f} deg over {len(still)} samples "
          f"(min {min(still):.4f}, max {max(still):.4f})")
    check(abs(mean - DEG) < STILL_MEAN_TOL, f"the still pose reads {mean:.4f} deg, commanded {DEG}")

    # jointflow-offline with the same re-zero, by sample and by time: bit for bit.
    for spec in (f"@{n}:{DEG}:1", f"{t_applied!r}:{DEG}"):
        out = run.path(f"offline-{len(spec)}.csv")
        o = subprocess.run([os.path.join(BIN, "jointflow-offline"), data, "-o", out, "--rezero-at", spec],
                           capture_output=True, text=True, timeout=300)
        check(o.returncode == 0, f"jointflow-offline --rezero-at {spec}: {o.stderr}")
        check(f"applied at sample {n}" in o.stderr, f"offline --rezero-at {spec}: {o.stderr}")
        check(same_file(live, out), f"lockstep with the command differs from jointflow-offline --rezero-at {spec}")
    plain = run.path("offline-plain.csv")
    subprocess.run([os.path.join(BIN, "jointflow-offline"), data, "-o", plain, "-q"], check=True, timeout=300)
    check(not same_file(live, plain), "the re-zero changed nothing (compared with no command)")

    # Lockstep replay of the recording: its applied command (command_result) goes back to the
    # fusion tagged with sample n; the output is the live one, bit for bit.
    fitter2 = run.start("fitter2", "jointflow-fitter", "-c", cfg, "--exit-at-end")
    fusion2 = run.start("fusion2", "jointflow-fusion", "-c", cfg, "--exit-at-end", "--angles-out",
                        run.path("replay-{joint}.csv"))
    fitter2.wait_log("ready")
    fusion2.wait_log("ready")
    replay = run.start("replay", "jointflow-replay", "-c", cfg, "--lockstep", "--fast", "--topic", "jointflow/imu",
                       "--topic", "jointflow/command_result", run.path("live.mcap"))
    for p in (replay, fitter2, fusion2):
        check(p.wait_exit(180) == 0, f"{p.name} failed:\n{p.text()[-2000:]}")
    check(same_file(run.path("replay-knee.csv"), live), "lockstep replay with the recorded command differs from live")
    check(f"re-zero to {DEG:g} deg at sample {n}" in replay.text(), f"replay log:\n{replay.text()[-1500:]}")


def post_zero(port, body, headers=None):
    h = {"Content-Type": "application/x-www-form-urlencoded"}
    h.update(headers or {})
    req = urllib.request.Request(f"http://127.0.0.1:{port}/zero", data=body.encode(), headers=h, method="POST")
    try:
        with urllib.request.urlopen(req, timeout=20) as r:
            return r.status, r.read().decode()
    except urllib.error.HTTPError as e:
        return e.code, e.read().decode()


def t_rezero_webview(run):
    """The web view's "zero now" (POST /zero, server side): refused without the command header,
    from a foreign origin, for an unknown joint or a non-number; relays the fusion's rejection
    (422) and its applied answer (200), after which the published angles say zero = command."""
    cfg = run.config("LIVE", gateway="source: SOURCE_SIM rate: 1 sim { duration_s: 40 seed: 7 }")
    fitter = run.start("fitter", "jointflow-fitter", "-c", cfg)
    fusion = run.start("fusion", "jointflow-fusion", "-c", cfg, "--angles-out", run.path("angles-{joint}.csv"))
    web = run.start("web", "jointflow-webview", "-c", cfg, "--port", "0", "--port-file", run.path("port"))
    fitter.wait_log("ready")
    fusion.wait_log("ready")
    web.wait_log("listening on")
    with open(run.path("port")) as f:
        port = int(f.read())
    gateway = run.start("gateway", "jointflow-gateway", "-c", cfg)
    angles = run.path("angles-knee.csv")
    hdr = {"X-Jointflow-Command": "zero"}
    for body, headers, want_status, want in (
            ("joint=knee", {}, 403, "missing header"),
            ("joint=knee", {**hdr, "Origin": "http://evil.example"}, 403, "another origin"),
            ("joint=ankle", hdr, 404, "unknown joint"),
            ("joint=knee&deg=abc", hdr, 400, "deg is not a finite number"),
            ("joint=knee&from_last=100", hdr, 422, "last_s must be in (0, 60]")):
        status, text = post_zero(port, body, headers)
        print(f"POST /zero {body} {headers}: {status} {text}")
        check(status == want_status and want in text, f"POST /zero {body}: {status} {text}")
    # Once angles have flowed for 1.5 s (the default from_last is 1 s; earlier the fusion rejects
    # it: "no angle output over the last 1 s"). The simulator walks: the zero is taken over the
    # last second of motion, which is what a button press mid-walk does.
    end = time.time() + 60
    while time.time() < end:
        rows = read_angles(angles)[1:-1] if os.path.exists(angles) else []
        finite = [float(r[0]) for r in rows if r[1] != "nan"]
        if finite and finite[-1] - finite[0] > 1.5:
            break
        time.sleep(0.2)
    status, text = post_zero(port, "joint=knee&deg=0", {**hdr, "Origin": f"http://127.0.0.1:{port}"})
    print(f"POST /zero joint=knee&deg=0: {status} {text}")
    check(status == 200 and json.loads(text).get("result") == "applied", f"POST /zero: {status} {text}")
    time.sleep(1.0)
    gateway.stop()
    for p in (web, fusion, fitter):
        check(p.stop() == 0, f"{p.name} exit")
    rows = read_angles(angles)
    check(rows[-1][rows[0].index("zero")] == "command", f"last angle's zero state: {rows[-1]}")
    totals = fusion.summary("commands")
    check(totals == dict(received=2, applied=1, rejected=1), f"fusion's command totals: {totals}")


if __name__ == "__main__":
    sys.exit(main({
        "rezero_lockstep": (t_rezero_lockstep, 190),
        "rezero_webview": (t_rezero_webview, 191),
    }))
