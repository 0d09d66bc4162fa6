"""Shared helpers of the Python binding tests: paths from the environment (set by ctest),
running the project's executables, and reading their CSV output at full precision."""
import csv
import os
import struct
import subprocess

import numpy as np

BIN_DIR = os.environ["JOINTFLOW_BIN_DIR"]
DATA_DIR = os.environ["JOINTFLOW_DATA_DIR"]
WORK_DIR = os.environ["JOINTFLOW_TEST_WORK"]
os.makedirs(WORK_DIR, exist_ok=True)

IMU_COLUMNS = ["gyr_t", "acc_t", "gyr_s", "acc_s"]


def bundled_recordings():
    names = sorted(n for n in os.listdir(DATA_DIR) if n.endswith(".csv"))
    assert names, "no bundled recordings in " + DATA_DIR
    return [os.path.join(DATA_DIR, n) for n in names]


def run_tool(name, *args):
    """Runs build/bin/NAME; fails the test with its stderr when it exits non-zero."""
    p = subprocess.run([os.path.join(BIN_DIR, name), *args], capture_output=True, text=True)
    if p.returncode != 0:
        raise AssertionError(f"{name} {' '.join(args)} exited {p.returncode}:\n{p.stderr}")
    return p


def read_csv_columns(path):
    """A CSV as {column: list of str}; the text is kept so numbers are parsed once, by float(),
    which is correctly rounded like the C++ reader's std::from_chars."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    return {name: [r[i] for r in body] for i, name in enumerate(header)}


def interchange_arrays(path):
    """The 13 interchange columns of PATH parsed in Python (not by the module under test)."""
    cols = read_csv_columns(path)
    out = {"t": np.array([float(v) for v in cols["t"]])}
    for name in IMU_COLUMNS:
        out[name] = np.array([[float(v) for v in cols[f"{name}_{a}"]] for a in "xyz"]).T.copy()
    return out


def bits(x):
    """float64 bit pattern, with every NaN mapped to one pattern: the CSV writes 'nan' for all."""
    x = float(x)
    if x != x:
        return "nan"
    return struct.unpack("<Q", struct.pack("<d", x))[0]


def first_difference(name, expected_texts, actual_values):
    """None when each text parses to exactly the bits of the value at its index, else a message."""
    if len(expected_texts) != len(actual_values):
        return f"{name}: {len(expected_texts)} rows expected, {len(actual_values)} got"
    for i, (text, value) in enumerate(zip(expected_texts, actual_values)):
        if bits(float(text)) != bits(value):
            return f"{name}[{i}]: CSV '{text}' != module {float(value)!r}"
    return None
