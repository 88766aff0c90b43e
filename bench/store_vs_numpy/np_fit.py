"""The import + fit a lab engineer would script instead of `rig import` + `rig fit`:
numpy.loadtxt of the CSV and numpy.linalg.lstsq of the paper's affine model Fm = A F + b
(12 parameters), then per reading the total-field error before (|Fm| - |F|) and after
(|F^| - |F|, F^ = A^-1 (Fm - b)) and their RMS.

    python3 np_fit.py FILE.csv
"""
import sys

import numpy as np


def main():
    path = sys.argv[1]
    with open(path) as f:
        header = [h.strip() for h in f.readline().split(",")]
    names = ["ref_x", "ref_y", "ref_z", "meas_x", "meas_y", "meas_z"]
    data = np.loadtxt(path, delimiter=",", skiprows=1, usecols=[header.index(n) for n in names])
    f, fm = data[:, :3], data[:, 3:]
    design = np.column_stack([f, np.ones(len(f))])
    p, *_ = np.linalg.lstsq(design, fm, rcond=None)  # fm = design @ p, p is 4 x 3
    a, b = p[:3].T, p[3]
    f_hat = np.linalg.solve(a, (fm - b).T).T
    total = np.linalg.norm(f, axis=1)
    before = np.linalg.norm(fm, axis=1) - total
    after = np.linalg.norm(f_hat, axis=1) - total
    rms = lambda e: float(np.sqrt(np.mean(e * e)))
    print(f"readings {len(f)} before_rms_nT {rms(before):.4f} after_rms_nT {rms(after):.4f}")
    print("A", np.array2string(a, precision=6).replace("\n", ""), "b", np.round(b, 3))


if __name__ == "__main__":
    main()
