"""Hostile input: wrong shapes, types, NaN/Inf, mismatched lengths, bad options give a clear
Python exception naming the argument (and the row/column), never a crash or a silent result."""
import os
import unittest

import numpy as np

import jointflow
from jf_test_support import WORK_DIR


def good(n=600):
    r = jointflow.simulate(duration_s=n / 100.0, seed=2)
    return [r["t"], r["gyr_t"], r["acc_t"], r["gyr_s"], r["acc_s"]]


class EstimateRejects(unittest.TestCase):
    def assert_error(self, exc, pattern, args, **kw):
        with self.assertRaisesRegex(exc, pattern):
            jointflow.estimate(*args, **kw)

    def test_shapes(self):
        a = good()
        self.assert_error(ValueError, r"gyr_t: expected shape \(N, 3\).*got \(600, 2\)",
                          [a[0], a[1][:, :2]] + a[2:])
        self.assert_error(ValueError, r"t: expected shape \(N,\), got \(600, 1\)",
                          [a[0][:, None]] + a[1:])
        self.assert_error(ValueError, r"acc_s: expected shape \(N, 3\).*got \(1800,\)",
                          a[:4] + [a[4].ravel()])
        self.assert_error(ValueError, r"t: no samples", [np.zeros(0)] + [np.zeros((0, 3))] * 4)
        self.assert_error(ValueError, r"acc_t: expected shape \(N, 3\).*got \(\)",
                          [a[0], a[1], 1.0, a[3], a[4]])

    def test_mismatched_lengths(self):
        a = good()
        self.assert_error(ValueError, r"gyr_s: has 599 rows but t has 600",
                          a[:3] + [a[3][:-1]] + a[4:])

    def test_non_finite_values_named_by_row_and_column(self):
        a = good()
        acc_s = a[4].copy()
        acc_s[57, 2] = np.nan
        self.assert_error(ValueError, r"acc_s\[57, 2\] is nan", a[:4] + [acc_s])
        gyr_t = a[1].copy()
        gyr_t[3, 0] = -np.inf
        self.assert_error(ValueError, r"gyr_t\[3, 0\] is -inf", [a[0], gyr_t] + a[2:])
        t = a[0].copy()
        t[10] = np.nan
        self.assert_error(ValueError, r"t\[10\] is nan", [t] + a[1:])

    def test_time_not_increasing(self):
        a = good()
        t = a[0].copy()
        t[100] = t[99]
        self.assert_error(ValueError, r"t\[100\] = .* is not after t\[99\]", [t] + a[1:])

    def test_types(self):
        a = good()
        self.assert_error(TypeError, r"gyr_t: expected real numbers, got an array of dtype <U",
                          [a[0], a[1].astype(str)] + a[2:])
        self.assert_error(TypeError, r"acc_t: expected real numbers.*complex",
                          [a[0], a[1], a[2] + 0j] + a[3:])
        self.assert_error(TypeError, r"gyr_s is None", a[:3] + [None] + a[4:])
        self.assert_error(TypeError, r"t: expected real numbers.*bool",
                          [a[0] > 1] + a[1:])
        self.assert_error(TypeError, r"gyr_t: expected real numbers.*object",
                          [a[0], np.array([object()] * 600)] + a[2:])

    def test_options(self):
        a = good()
        self.assert_error(ValueError, r"window must be >= 10 samples, or 0 for window_s \(got 5", a, window=5)
        self.assert_error(ValueError, r"order must be >= 1", a, order=0)
        self.assert_error(ValueError, r"hop must be >= 0", a, hop=-1)
        self.assert_error(ValueError, r"invalid parameters: hop is more than 100 windows", a, window=500, hop=60000)
        self.assert_error(ValueError, r"acc_smoothing", a, acc_smoothing=-1.0)
        self.assert_error(ValueError, r"acc_smoothing must be finite", a, acc_smoothing=float("nan"))
        self.assert_error(ValueError, r"flexion_sign must be 'auto', \+1 or -1 \(got 2\)", a,
                          flexion_sign=2)
        self.assert_error(ValueError, r"flexion_sign .*got True", a, flexion_sign=True)
        self.assert_error(ValueError, r"zero_at '1-2': missing ':'", a, zero_at="1-2")
        self.assert_error(ValueError, r"zero_at '1:x': T1 is not a finite number", a, zero_at="1:x")
        self.assert_error(ValueError, r"zero_at: t0 must be less than t1", a, zero_at=(3, 1))
        self.assert_error(ValueError, r"zero_at: 1 items", a, zero_at=(3,))
        self.assert_error(ValueError, r"zero_at: t1 is not finite", a, zero_at=(0, float("inf")))
        self.assert_error(TypeError, r"zero_at: got <class 'dict'>", a, zero_at={})
        self.assert_error(ValueError, r"zero_at 100:200 lies outside the recording", a,
                          zero_at=(100, 200))
        with self.assertRaises(TypeError):  # options are keyword-only
            jointflow.estimate(*a, 400)

    def test_too_short_for_a_window_is_all_nan_not_an_error(self):
        # The CLI warns and writes nan rows; the module returns them (status initialising).
        # 1.2 s: shorter than a window and than the fast start's 1.5 s of motion.
        a = good(120)
        r = jointflow.estimate(*a)
        self.assertEqual(len(r["angle_deg"]), 120)
        self.assertTrue(np.all(np.isnan(r["angle_deg"])))
        self.assertEqual(set(r["status"].tolist()), {"initialising"})
        self.assertEqual(len(r["params"]["index"]), 0)


class SimulateAndReadRejects(unittest.TestCase):
    def test_simulate(self):
        with self.assertRaisesRegex(TypeError, r"unexpected keyword argument 'duration'.*duration_s"):
            jointflow.simulate(duration=10)
        with self.assertRaisesRegex(ValueError, r"rate_hz"):
            jointflow.simulate(rate_hz=-5)
        with self.assertRaisesRegex(ValueError, r"duration_s: must be finite"):
            jointflow.simulate(duration_s=float("nan"))
        with self.assertRaisesRegex(TypeError, r"wobble_deg: expected a number"):
            jointflow.simulate(wobble_deg="1")
        with self.assertRaisesRegex(ValueError, r"slips: sensor must be 'T' or 'S'"):
            jointflow.simulate(duration_s=5, slips=[("X", 1, 10)])
        with self.assertRaisesRegex(ValueError, r"slips: each item must be"):
            jointflow.simulate(duration_s=5, slips=[(1,)])
        with self.assertRaisesRegex(ValueError, r"seed: expected a non-negative integer"):
            jointflow.simulate(seed=-1)
        with self.assertRaisesRegex(ValueError, r"mount_rotvec_t: expected 3 numbers"):
            jointflow.simulate(mount_rotvec_t=(1, 2))

    def test_read_csv(self):
        with self.assertRaises(FileNotFoundError):
            jointflow.read_csv(os.path.join(WORK_DIR, "no-such-file.csv"))
        bad = os.path.join(WORK_DIR, "bad.csv")
        with open(bad, "w") as f:
            f.write("t,gyr_t_x\n0,1\n")
        with self.assertRaisesRegex(ValueError, r"bad.csv.*missing"):
            jointflow.read_csv(bad)
        with self.assertRaisesRegex(ValueError, r"gyro_unit must be"):
            jointflow.read_csv(bad, gyro_unit="rpm")


if __name__ == "__main__":
    unittest.main()
