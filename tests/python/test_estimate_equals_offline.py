"""jointflow.estimate() against jointflow-offline, bit for bit, on every bundled recording
(default options, and one run with every option changed), angles and the parameter table."""
import os
import unittest

import numpy as np

import jointflow
from jf_test_support import (IMU_COLUMNS, WORK_DIR, bits, bundled_recordings, first_difference,
                             interchange_arrays, read_csv_columns, run_tool)

ANGLE_COLUMNS = ["t", "angle_deg", "angle_gyro_deg", "angle_acc_deg"]
PARAM_FLOATS = ["t_begin", "t_end", "cost_j", "cost_o", "axis_info"]
PARAM_INTS = ["index", "window_index", "boundary_sample", "fit_first_sample", "fit_last_sample",
              "version", "slip_sample"]


class EstimateEqualsOffline(unittest.TestCase):
    def compare(self, recording, cli_args, kwargs, tag):
        angles_csv = os.path.join(WORK_DIR, f"{tag}.angles.csv")
        params_csv = os.path.join(WORK_DIR, f"{tag}.params.csv")
        run_tool("jointflow-offline", recording, "-q", "-o", angles_csv, "--params-out", params_csv,
                 *cli_args)
        data = interchange_arrays(recording)
        r = jointflow.estimate(data["t"], data["gyr_t"], data["acc_t"], data["gyr_s"],
                               data["acc_s"], **kwargs)

        want = read_csv_columns(angles_csv)
        self.assertGreater(len(want["t"]), 1000, recording)
        for col in ANGLE_COLUMNS:
            self.assertIsNone(first_difference(f"{tag} {col}", want[col], r[col]))
        self.assertEqual([int(v) for v in want["params_version"]], r["params_version"].tolist())
        self.assertEqual(want["status"], r["status"].tolist())
        self.assertEqual(r["angle_deg"].dtype, np.float64)
        # The run must have reached tracking, or the comparison says little.
        self.assertIn("tracking", r["status"].tolist(), tag)

        pw = read_csv_columns(params_csv)
        p = r["params"]
        self.assertGreater(len(pw["index"]), 3, tag)
        self.assertEqual(len(pw["index"]), len(p["index"]), tag)
        for col in PARAM_FLOATS:
            self.assertIsNone(first_difference(f"{tag} params {col}", pw[col], p[col]))
        for vec in ["j_t", "j_s", "o_t", "o_s"]:
            for a, axis in enumerate("xyz"):
                self.assertIsNone(first_difference(f"{tag} params {vec}_{axis}", pw[f"{vec}_{axis}"],
                                                   p[vec][:, a]))
        for col in PARAM_INTS:
            self.assertEqual([int(v) for v in pw[col]], p[col].tolist(), f"{tag} params {col}")
        self.assertEqual(pw["kind"], p["kind"].tolist())
        self.assertEqual(pw["status"], p["status"].tolist())
        self.assertEqual(pw["note"], p["note"])
        return r

    def test_default_options_every_recording(self):
        for rec in bundled_recordings():
            with self.subTest(recording=os.path.basename(rec)):
                self.compare(rec, [], {}, "default-" + os.path.basename(rec))

    def test_every_option_changed(self):
        rec = bundled_recordings()[0]
        cli = ["--window", "400", "--order", "4", "--hop", "200", "--acc-smoothing", "0.1",
               "--zero-at", "1:3=5", "--flexion-sign", "-1"]
        kw = dict(window=400, order=4, hop=200, acc_smoothing=0.1, zero_at=(1, 3, 5),
                  flexion_sign=-1)
        r1 = self.compare(rec, cli, kw, "options-tuple")
        kw["zero_at"] = "1:3=5"
        r2 = self.compare(rec, cli, kw, "options-string")
        self.assertEqual([bits(v) for v in r1["angle_deg"]], [bits(v) for v in r2["angle_deg"]])
        # The options did change the result (else this test would not test them).
        d = interchange_arrays(rec)
        r0 = jointflow.estimate(d["t"], d["gyr_t"], d["acc_t"], d["gyr_s"], d["acc_s"])
        self.assertNotEqual([bits(v) for v in r0["angle_deg"]], [bits(v) for v in r1["angle_deg"]])

    def test_read_csv_gives_the_same_arrays(self):
        for rec in bundled_recordings():
            mine = interchange_arrays(rec)
            theirs = jointflow.read_csv(rec)
            for col in ["t"] + IMU_COLUMNS:
                self.assertEqual(mine[col].shape, theirs[col].shape)
                self.assertTrue(np.array_equal(mine[col].view(np.uint64), theirs[col].view(np.uint64)),
                                f"{rec} {col}")
            self.assertIn("ref_deg", theirs)
            self.assertEqual(theirs["repaired_values"], 0)

    def test_other_array_types_give_the_same_angles(self):
        # float32-free conversions that must not change a bit: Fortran order, lists.
        rec = bundled_recordings()[0]
        d = interchange_arrays(rec)
        base = jointflow.estimate(d["t"], d["gyr_t"], d["acc_t"], d["gyr_s"], d["acc_s"])
        f = jointflow.estimate(d["t"].tolist(), np.asfortranarray(d["gyr_t"]), d["acc_t"].tolist(),
                               d["gyr_s"][::1], np.asfortranarray(d["acc_s"]))
        self.assertEqual([bits(v) for v in base["angle_deg"]], [bits(v) for v in f["angle_deg"]])


if __name__ == "__main__":
    unittest.main()
