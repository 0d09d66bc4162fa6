#!/usr/bin/env python3
"""Input and output formats of jointflow-offline (issue 11, sections 1 and 4), with the real binary.

    formats_test.py dialects|unit_messages|xsens_dot|mot

dialects       a recording rewritten as a spreadsheet in another locale would write it (';' between
               fields, decimal commas, other column names, time in ms) reads, with --columns and
               --time-unit, to exactly the angles of the original file.
unit_messages  wrong units are refused (exit 2), every problem in one message, each naming the
               option that fixes it, in the user's terms: time in ms read as s, rad/s read as
               deg/s, g read as m/s^2.
xsens_dot      two Movella DOT exports (one per sensor, written here from the documented layout:
               preamble, PacketCounter, SampleTimeFine in us wrapping at 2^32, Acc in m/s^2, Gyr in
               deg/s, extra columns), with different start and stop times and lost packets, join to
               exactly the angles of an interchange file of the rows both sensors have; the counts
               of lost, unmatched and outside rows are reported.
mot            --format mot writes an OpenSim motion file; it is read here by a parser written from
               the format's description (not by the program's code) and holds exactly the angle
               CSV's angles.
Env: JF_BIN_DIR, JF_DATA_DIR."""
import csv
import math
import os
import re
import subprocess
import sys
import tempfile

BIN = os.environ.get("JF_BIN_DIR", "build/bin")
DATA = os.environ.get("JF_DATA_DIR", "data")
OFFLINE = os.path.join(BIN, "jointflow-offline")
RING = os.path.join(DATA, "ring_t2_rigid_34.csv")       # 40 Hz, with ref_deg
CIRCLE = os.path.join(DATA, "openaxes_circle-100.csv")  # 125 Hz, t with at most 3 decimals

OURS = ["t"] + [f"{k}_{s}_{a}" for s in "ts" for k in ("gyr", "acc") for a in "xyz"]


class Failure(Exception):
    pass


def check(cond, msg):
    if not cond:
        raise Failure(msg)


def offline(*args, expect=0):
    r = subprocess.run([OFFLINE, *args], capture_output=True, text=True, timeout=120)
    check(r.returncode == expect, f"jointflow-offline {' '.join(args)}: exit {r.returncode}, "
                                  f"expected {expect}:\n{r.stderr[-3000:]}")
    return r


def read(path):
    with open(path, newline="") as f:
        return f.read()


def table(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


# ---- dialects -----------------------------------------------------------------------------------
def their_name(ours):
    if ours == "t":
        return "Time [ms]"
    kind, s, a = ours.split("_")
    return f"{'Gyr' if kind == 'gyr' else 'Acc'}{a.upper()} {'thigh' if s == 't' else 'shank'}"


def ms_text(t):
    """'0.008' -> '8': the decimal point moved by three places as text, so the file holds exactly
    the original time in ms (an integer here) and /1000 gives back the original double."""
    ip, _, fp = t.partition(".")
    fp = (fp + "000")[:3] if len(fp) <= 3 else None
    check(fp is not None, f"time {t} has more than 3 decimals")
    v = (ip + fp).lstrip("0")
    return v or "0"


def t_dialects(work):
    hdr, rows = table(CIRCLE)
    ix = {n: i for i, n in enumerate(hdr)}
    loc = os.path.join(work, "locale.csv")
    with open(loc, "w", newline="") as f:
        # Columns in another order, other names, an extra column, ';' and decimal commas.
        order = ["t"] + [c for c in OURS[1:]][::-1]
        f.write(";".join(["Temperature"] + [their_name(c) for c in order]) + "\r\n")
        for r in rows:
            vals = [ms_text(r[ix["t"]])] + [r[ix[c]].replace(".", ",") for c in order[1:]]
            f.write(";".join(["21,5"] + vals) + "\r\n")
    cols = ",".join(f"{c}={their_name(c)}" for c in OURS)
    ref = os.path.join(work, "ref.csv")
    offline(CIRCLE, "-q", "-o", ref)
    # Without the map: refused with the names the file has and how to map them.
    r = offline(loc, "--time-unit", "ms", "-o", os.path.join(work, "x.csv"), expect=2)
    check("missing required column(s)" in r.stderr and "'GyrX thigh'" in r.stderr and "--columns" in r.stderr
          and "separated by ';'" in r.stderr, f"unhelpful missing-column message:\n{r.stderr}")
    out = os.path.join(work, "loc_out.csv")
    offline(loc, "--columns", cols, "--time-unit", "ms", "-q", "-o", out)
    check(read(out) == read(ref), "the locale-style file does not give exactly the original's angles")
    # Forced delimiter/decimal give the same; a wrong forced decimal names the field and the fix.
    out2 = os.path.join(work, "loc_out2.csv")
    offline(loc, "--columns", cols, "--time-unit", "ms", "--delimiter", ";", "--decimal", ",", "-q", "-o", out2)
    check(read(out2) == read(ref), "forced ';' and ',' differ from detected")
    r = offline(loc, "--columns", cols, "--time-unit", "ms", "--decimal", ".", "-o", out2, expect=2)
    check(re.search(r"locale\.csv:2: field '[^']+': '[^']*,[^']*' is not a number \(decimal comma\? pass --decimal ,\)",
                    r.stderr), f"decimal message:\n{r.stderr}")
    # A column map naming a column the file lacks says so.
    r = offline(loc, "--columns", cols.replace("AccZ shank", "AccZ_shank"), "--time-unit", "ms", "-o", out2, expect=2)
    check("acc_s_z (mapped to 'AccZ_shank', not in the header)" in r.stderr, f"map message:\n{r.stderr}")
    r = offline(loc, "--columns", "knee=Time", "-o", out2, expect=2)
    check("--columns: column map: 'knee' is not one of our columns" in r.stderr, f"bad map message:\n{r.stderr}")


# ---- unit messages ----------------------------------------------------------------------------
def rewrite(src, dst, time_scale=1.0, acc_scale=1.0):
    hdr, rows = table(src)
    ix = {n: i for i, n in enumerate(hdr)}
    with open(dst, "w") as f:
        f.write(",".join(hdr) + "\n")
        for r in rows:
            v = list(r)
            v[ix["t"]] = repr(float(r[ix["t"]]) * time_scale)
            for c in OURS:
                if c.startswith("acc"):
                    v[ix[c]] = repr(float(r[ix[c]]) * acc_scale)
            f.write(",".join(v) + "\n")


def t_unit_messages(work):
    ms = os.path.join(work, "ms.csv")
    rewrite(RING, ms, time_scale=1000.0)
    out = os.path.join(work, "o.csv")
    r = offline(ms, "-o", out, expect=2)
    check(re.search(r"column 't': the median time step is 25 s, a rate of 0\.04 Hz.*pass --time-unit ms if t is in "
                    r"ms \(40 Hz\)", r.stderr), f"time unit not detected:\n{r.stderr}")
    check(not os.path.exists(out), "an output was written for a refused file")
    # rad/s declared as deg/s: refused, not 5,858 rows of nan.
    r = offline(RING, "--gyro-unit", "deg/s", "-o", out, expect=2)
    check(r.stderr.count("looks like it is in rad/s; pass --gyro-unit rad/s") == 2,
          f"both gyros should be named:\n{r.stderr}")
    # Every problem at once: time in ms, accelerometers in g declared as m/s^2 (both sensors).
    g_ms = os.path.join(work, "g_ms.csv")
    rewrite(RING, g_ms, time_scale=1000.0, acc_scale=1 / 9.80665)
    r = offline(g_ms, "-o", out, expect=2)
    check("3 unit problems:" in r.stderr and "--time-unit ms" in r.stderr and
          r.stderr.count("pass --acc-unit g") == 2, f"not every problem reported:\n{r.stderr}")
    check("CsvReadOptions" not in r.stderr and "AccUnit" not in r.stderr, f"internal names in:\n{r.stderr}")
    # And the fixes named work, together.
    offline(g_ms, "--time-unit", "ms", "--acc-unit", "g", "-q", "-o", out)
    check(len(table(out)[1]) == 2719, "the fixed run does not give every row")


# ---- Movella DOT ------------------------------------------------------------------------------
WRAP = 1 << 32


def write_dot(path, tag, rows):
    """rows: (packet_counter, sample_time_fine_us, acc m/s^2 [3], gyr deg/s [3]). Layout of a DOT
    export: a few preamble lines, then PacketCounter, SampleTimeFine, Euler, Acc, Gyr, Status."""
    with open(path, "w") as f:
        f.write(f"DeviceTag:,{tag}\nFirmwareVersion:,2.6.0\nAppVersion:,2023.0.0\nSyncStatus:,Synced\n"
                "Filter Profile:,General\nMeasurement Mode:,Custom Mode 4\n\n")
        f.write("PacketCounter,SampleTimeFine,Euler_X,Euler_Y,Euler_Z,Acc_X,Acc_Y,Acc_Z,Gyr_X,Gyr_Y,Gyr_Z,Status\n")
        for pc, st, acc, gyr in rows:
            f.write(",".join([str(pc % 65536), str(st % WRAP), "1.5", "-2.25", "90.0"] + acc + gyr + ["0"]) + "\n")


def t_xsens_dot(work):
    hdr, rows = table(RING)
    ix = {n: i for i, n in enumerate(hdr)}
    period_us = 25000  # the recording's 40 Hz
    start = WRAP - 30 * 1000000  # SampleTimeFine wraps 30 s in
    n = len(rows)
    deg = lambda s: repr(math.degrees(float(s)))  # noqa: E731
    series = {}
    for sensor, first, last, lost in (("t", 0, n - 40, {100, 101, 102, 900}), ("s", 20, n - 1, {500, 1500, 1501})):
        pc0 = 65530 if sensor == "t" else 7  # PacketCounter wraps too
        out = []
        for i in range(first, last + 1):
            if i in lost:
                continue
            acc = [rows[i][ix[f"acc_{sensor}_{a}"]] for a in "xyz"]
            gyr = [deg(rows[i][ix[f"gyr_{sensor}_{a}"]]) for a in "xyz"]
            # The shank's clock runs 3 ms off the thigh's: within half a period, still a pair.
            out.append((pc0 + i, start + i * period_us + (3000 if sensor == "s" else 0), acc, gyr, i))
        series[sensor] = out
    a, b = os.path.join(work, "thigh_dot.csv"), os.path.join(work, "shank_dot.csv")
    write_dot(a, "thigh", [r[:4] for r in series["t"]])
    write_dot(b, "shank", [r[:4] for r in series["s"]])
    # What the join must give: the rows both have, at the thigh's time from the first pair.
    s_by_i = {r[4]: r for r in series["s"]}
    both = [(r, s_by_i[r[4]]) for r in series["t"] if r[4] in s_by_i]
    t0 = both[0][0][1]
    exp = os.path.join(work, "expected.csv")
    with open(exp, "w") as f:
        f.write(",".join(OURS) + "\n")
        for rt, rs in both:
            f.write(",".join([repr((rt[1] - t0) / 1e6)] + rt[3] + rt[2] + rs[3] + rs[2]) + "\n")
    want = os.path.join(work, "want.csv")
    offline(exp, "--gyro-unit", "deg/s", "-q", "-o", want)
    got = os.path.join(work, "got.csv")
    r = offline("--thigh", a, "--shank", b, "--vendor", "xsens-dot", "-o", got)
    check(read(got) == read(want), "the joined DOT files do not give exactly the angles of the rows both have")
    # Counts: thigh lost 4 packets, shank 3; thigh rows 0..19 are before the shank starts; shank
    # rows after the thigh's last are outside; thigh rows 500, 1500, 1501 and shank rows 100..102,
    # 900 have no partner.
    m = re.search(r"joined (\d+) pairs from (\d+) thigh and (\d+) shank rows; lost packets \(PacketCounter gaps\) "
                  r"thigh (\d+), shank (\d+); outside the common span thigh (\d+), shank (\d+); without a partner "
                  r"thigh (\d+), shank (\d+)", r.stderr)
    check(m, f"no join summary:\n{r.stderr}")
    got_counts = tuple(int(x) for x in m.groups())
    exp_counts = (len(both), len(series["t"]), len(series["s"]), 4, 3, 20, 39, 3, 4)
    check(got_counts == exp_counts, f"join counts {got_counts}, expected {exp_counts}")
    # Units: the DOT's gyro is deg/s; a file in rad/s written as a DOT export is refused.
    bad = os.path.join(work, "rad_dot.csv")
    write_dot(bad, "thigh", [(r[0], r[1], r[2], [repr(math.radians(float(g))) for g in r[3]]) for r in series["t"]])
    r = offline("--thigh", bad, "--shank", b, "-o", got + "2", expect=2)
    check("thigh (T) gyroscope" in r.stderr and "rad/s" in r.stderr, f"rad/s DOT not refused:\n{r.stderr}")
    # A broken field names file, line and field (line 9 = first data row after 7 preamble lines + header).
    lines = read(a).splitlines()
    lines[8] = lines[8].replace(lines[8].split(",")[1], "12x", 1)
    broken = os.path.join(work, "broken.csv")
    with open(broken, "w") as f:
        f.write("\n".join(lines) + "\n")
    r = offline("--thigh", broken, "--shank", b, "-o", got + "3", expect=2)
    check("broken.csv:9: field 'SampleTimeFine': '12x'" in r.stderr, f"broken field message:\n{r.stderr}")


# ---- OpenSim .mot -----------------------------------------------------------------------------
def parse_mot(path):
    """An OpenSim Storage/.mot file as documented: a header of lines ending with a line
    'endheader'; in it the first line is the name and 'key=value' lines (version, nRows, nColumns,
    inDegrees); then one line of column labels and nRows lines of nColumns numbers, separated by
    tabs (OpenSim also accepts spaces; we require tabs, which is what we write)."""
    with open(path) as f:
        lines = f.read().split("\n")
    check(lines[-1] == "", "the file does not end with a newline")
    lines = lines[:-1]
    end = lines.index("endheader")
    header = {}
    for ln in lines[1:end]:
        key, eq, value = ln.partition("=")
        check(eq == "=", f"header line {ln!r} is not key=value")
        header[key.strip()] = value.strip()
    labels = lines[end + 1].split("\t")
    data = [[float(x) for x in ln.split("\t")] for ln in lines[end + 2:]]
    return lines[0], header, labels, data


def t_mot(work):
    mot = os.path.join(work, "knee.mot")
    angles = os.path.join(work, "angles.csv")
    r = offline(RING, "--format", "mot", "-o", mot)
    offline(RING, "-q", "-o", angles)
    name, header, labels, data = parse_mot(mot)
    check(name.strip() != "", "no name line")
    check(header.get("version") == "1", f"version {header.get('version')}")
    check(header.get("inDegrees") == "yes", "not inDegrees=yes")
    check(labels == ["time", "knee_angle_r"], f"labels {labels}")
    check(int(header["nColumns"]) == len(labels), "nColumns differs from the labels")
    check(int(header["nRows"]) == len(data), f"nRows {header['nRows']} but {len(data)} rows")
    check(all(len(row) == len(labels) for row in data), "a row with the wrong number of values")
    _, rows = table(angles)
    want = [(float(x[0]), float(x[1])) for x in rows if x[1] != "nan"]
    check(len(want) == len(data) and len(want) > 2000, f"{len(data)} mot rows, {len(want)} angles in the CSV")
    check(all(math.isfinite(v) for row in data for v in row), "a non-finite value in the .mot")
    check([tuple(row) for row in data] == want, "the .mot values differ from the angle CSV's")
    times = [row[0] for row in data]
    check(all(b > a for a, b in zip(times, times[1:])), "time does not increase")
    check(f"{len(rows) - len(want)} rows without an angle yet (initialising) left out" in r.stderr,
          f"left-out rows not reported:\n{r.stderr}")
    offline(RING, "--format", "mot", "--mot-column", "knee angle", "-o", mot, expect=2)


TESTS = {"dialects": t_dialects, "unit_messages": t_unit_messages, "xsens_dot": t_xsens_dot, "mot": t_mot}


def main():
    name = sys.argv[1] if len(sys.argv) > 1 else ""
    if name not in TESTS:
        print("usage: formats_test.py " + "|".join(TESTS))
        return 2
    with tempfile.TemporaryDirectory(prefix=f"jf-formats-{name}-") as work:
        try:
            TESTS[name](work)
        except Failure as e:
            print(f"FAIL {name}: {e}")
            return 1
    print(f"PASS {name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
