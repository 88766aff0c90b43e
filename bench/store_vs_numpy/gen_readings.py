"""Simulated paired readings in rig's import CSV format (DESIGN.md, "Store"), seeded.

Attitudes are spread over the sphere (a uniformly random rotation each); the reference is the
site field in the rotated sensor frame; the measured field is A F + b + 10 nT Gaussian noise,
with A near identity and b a few hundred nT. Every reading is in the fit set.

    python3 gen_readings.py --n 100000 --seed 13 --out readings.csv
"""
import argparse

import numpy as np

SITE_NT = np.array([27500.0, 1800.0, 44000.0])  # north, east, down: a mid-latitude field
NOISE_NT = 10.0
HEADER = "label,set,phi_deg,gamma_deg,theta_deg,ref_x,ref_y,ref_z,meas_x,meas_y,meas_z"


def rotations(rng, n):
    """n uniformly random rotation matrices (from unit quaternions) and z-x-y Euler angles."""
    q = rng.standard_normal((n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q.T
    r = np.empty((n, 3, 3))
    r[:, 0, 0] = 1 - 2 * (y * y + z * z)
    r[:, 0, 1] = 2 * (x * y - w * z)
    r[:, 0, 2] = 2 * (x * z + w * y)
    r[:, 1, 0] = 2 * (x * y + w * z)
    r[:, 1, 1] = 1 - 2 * (x * x + z * z)
    r[:, 1, 2] = 2 * (y * z - w * x)
    r[:, 2, 0] = 2 * (x * z - w * y)
    r[:, 2, 1] = 2 * (y * z + w * x)
    r[:, 2, 2] = 1 - 2 * (x * x + y * y)
    # R = Rz(phi) Rx(gamma) Ry(theta): the commanded angles of a three-axis table.
    gamma = np.degrees(np.arcsin(np.clip(r[:, 2, 1], -1.0, 1.0)))
    phi = np.degrees(np.arctan2(-r[:, 0, 1], r[:, 1, 1])) % 360.0
    theta = np.degrees(np.arctan2(-r[:, 2, 0], r[:, 2, 2]))
    return r, phi, gamma, theta


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, required=True, help="number of readings")
    parser.add_argument("--seed", type=int, default=13)
    parser.add_argument("--out", required=True)
    args = parser.parse_args()

    rng = np.random.default_rng(args.seed)
    a = np.eye(3) + rng.normal(0.0, 0.02, (3, 3))  # scale and cross-axis errors, soft iron
    b = rng.uniform(-600.0, 600.0, 3)  # hard iron, nT
    r, phi, gamma, theta = rotations(rng, args.n)
    ref = np.einsum("nji,j->ni", r, SITE_NT)  # R^T F_site: the field in the sensor frame
    meas = ref @ a.T + b + rng.normal(0.0, NOISE_NT, (args.n, 3))

    width = len(str(args.n - 1))
    labels = np.char.add("r", np.char.zfill(np.arange(args.n).astype(str), width))
    table = np.column_stack([labels, np.full(args.n, "fit"),
                             np.char.mod("%.4f", phi), np.char.mod("%.4f", gamma),
                             np.char.mod("%.4f", theta)]
                            + [np.char.mod("%.3f", c) for c in ref.T]
                            + [np.char.mod("%.3f", c) for c in meas.T])
    with open(args.out, "w", newline="\n") as out:
        out.write(HEADER + "\n")
        np.savetxt(out, table, fmt="%s", delimiter=",")


if __name__ == "__main__":
    main()
