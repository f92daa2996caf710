"""Writes the FDC 1.3-layout test files of this folder (level-4 MAT-files), from the numbers of
the project's reference folder (tests/data/beaver/: FDC's golden derivatives and FDC's cruise
trim cr4560 quoted in its README). These are files of FDC's layout made here, not FDC's own
files. Run from the repository root with a Python that has scipy and numpy:

    target/interop-venv/bin/python tests/data/fdc/make_fdc_files.py

Layout (docs/file-formats.md, "FDC 1.3 files"): xinco (12x1, [V alpha beta p q r psi theta phi
xe ye H]), uaero0 (4x1, [deltae deltaa deltar deltaf] rad), uprop0 (2x1, [n RPM; pz inHg]),
xdot0 (12x1), and the flight-condition variables gamma (rad) and psidot (rad/s).

cr4560.lin is written by dasmat itself (its own level-4 writer), at the state and inputs of
cr4560.tri:  dasmat linearize --from tests/data/fdc/cr4560.tri --outputs nz,alpha --mat tests/data/fdc/cr4560.lin
"""
import csv
import os

import numpy as np
import scipy.io as sio

here = os.path.dirname(os.path.abspath(__file__))
golden = os.path.join(here, "..", "beaver", "golden_derivatives.csv")

def col(v):
    return np.array(v, dtype=float).reshape(-1, 1)

with open(golden) as f:
    for row in csv.DictReader(f):
        name = row["file"]
        if name == "test.tri":
            continue  # not an FDC cruise file name; the three crNNNN points suffice
        g = {k: float(v) for k, v in row.items() if k != "file"}
        x = [g["V"], g["alpha"], g["beta"], 0, 0, 0, 0, g["theta"], 0, 0, 0, g["H"]]
        xdot = [g[k + "dot"] for k in ["V", "alpha", "beta", "p", "q", "r", "psi", "theta", "phi", "xe", "ye", "H"]]
        sio.savemat(os.path.join(here, name), {
            "xinco": col(x),
            "uaero0": col([g["deltae"], g["deltaa"], g["deltar"], g["deltaf"]]),
            "uprop0": col([g["n"], g["pz"]]),
            "xdot0": col(xdot),
        }, format="4")

# FDC's level-flight trim at 45 m/s, 1828.8 m, n = 1800 RPM, deltaf = 0 (README of the
# reference folder): alpha = theta, p = q = r = phi = psi = 0.
a = 0.14438876
sio.savemat(os.path.join(here, "cr4560.tri"), {
    "xinco": col([45.0, a, -0.01471330, 0, 0, 0, 0, a, 0, 0, 0, 1828.8]),
    "uaero0": col([-0.04252208, 0.00914145, -0.04597138, 0.0]),
    "uprop0": col([1800.0, 21.071626]),
    "gamma": np.array([[0.0]]),
    "psidot": np.array([[0.0]]),
}, format="4")
