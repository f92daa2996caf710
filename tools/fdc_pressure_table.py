#!/usr/bin/env python3
"""Writes core-nostd/src/atmosphere/fdc_pressure_table.rs: FDC's static pressure as piecewise
polynomials of the altitude, for the f64 path of `atmosphere::FdcAtmosphere`.

    python3 tools/fdc_pressure_table.py > core-nostd/src/atmosphere/fdc_pressure_table.rs

FDC 1.3's troposphere (reference/beaver/README.md), exactly, with H the altitude (m):

    T = 288.15 - 0.0065 H,  g = 9.80665 (6371020 / (6371020 + H))^2,
    ps = 101325 (T / 288.15)^(g / 1.86584)  (Pa).

Rows k = 0 .. 32 have centres Hk = -812.5 + 375 k (m); row k holds the coefficients c0 .. c6 of
ps(Hk + d) ~ c0 + c1 d + ... + c6 d^6 for |d| <= 190 m, c0 as two doubles (high and low), (a little more than the half-width,
187.5 m, so that an altitude rounded to either neighbour is covered). Each row interpolates ps
at seven Chebyshev points of [-190, 190], in decimal arithmetic at 60 digits; the coefficients
are then rounded to the nearest double. The script checks every row over 401 points: the
interpolant must be within 2^-60 (relative) of ps (the rounded coefficients are within about
2.4e-18), and the evaluation of `fdc.rs` in doubles (simulated here with Python's floats, the
same IEEE operations in the same order) within 0.61 ulp of ps: 0.5 of the last rounding and
at most 0.11 from the rest (largest at |d| near 185 m in rows 25-29, where ps is just under
2^15 Pa).
"""
import decimal
import math
import struct
import sys
from decimal import Decimal as D

decimal.getcontext().prec = 60

ROWS = 33
FIRST_CENTRE = -812.5
WIDTH = 375.0
REACH = 190.0
DEGREE = 6


def ps(h: D) -> D:
    t = D("288.15") - D("0.0065") * h
    r = D(6371020)
    g = D("9.80665") * (r / (r + h)) ** 2
    return D(101325) * ((t / D("288.15")).ln() * (g / D("1.86584"))).exp()


def powers(d: D):
    """1, d, d^2, ... d^DEGREE (decimal's 0 ** 0 is an error)."""
    out = [D(1)]
    for _ in range(DEGREE):
        out.append(out[-1] * d)
    return out


def solve(a, b):
    """Gaussian elimination with partial pivoting, in decimal."""
    n = len(b)
    m = [row[:] + [b[i]] for i, row in enumerate(a)]
    for c in range(n):
        p = max(range(c, n), key=lambda i: abs(m[i][c]))
        m[c], m[p] = m[p], m[c]
        for i in range(c + 1, n):
            f = m[i][c] / m[c][c]
            for j in range(c, n + 1):
                m[i][j] -= f * m[c][j]
    x = [D(0)] * n
    for i in reversed(range(n)):
        s = m[i][n] - sum(m[i][j] * x[j] for j in range(i + 1, n))
        x[i] = s / m[i][i]
    return x


def evaluate(c, d: float) -> float:
    """The f64 evaluation of `fdc.rs` over a row (c0 high, c0 low, c1 .. c6):
    c0_hi + (c0_lo + d (c1 + c2 d + ... + c6 d^5)), the inner polynomial in Estrin's order."""
    d2 = d * d
    d4 = d2 * d2
    q = ((c[2] + c[3] * d) + d2 * (c[4] + c[5] * d)) + d4 * (c[6] + c[7] * d)
    return c[0] + (c[1] + d * q)


def ulp(x: float) -> float:
    return math.ulp(x)


def bits(x: float) -> int:
    return struct.unpack("<Q", struct.pack("<d", x))[0]


rows = []
worst_fit = D(0)
worst_ulp = 0.0
for k in range(ROWS):
    centre = FIRST_CENTRE + WIDTH * k
    nodes = [D(REACH * math.cos(math.pi * (j + 0.5) / (DEGREE + 1))) for j in range(DEGREE + 1)]
    a = [powers(d) for d in nodes]
    b = [ps(D(centre) + d) for d in nodes]
    exact_coeffs = solve(a, b)
    c0_hi = float(exact_coeffs[0])
    row = [c0_hi, float(exact_coeffs[0] - D(c0_hi))] + [float(c) for c in exact_coeffs[1:]]
    for j in range(401):
        d = -REACH + 2 * REACH * j / 400
        exact = ps(D(centre) + D(d))
        poly = sum(c * p for c, p in zip(exact_coeffs, powers(D(d))))
        worst_fit = max(worst_fit, abs(poly - exact) / exact)
        got = evaluate(row, d)
        worst_ulp = max(worst_ulp, float(abs(D(got) - exact)) / ulp(float(exact)))
    rows.append(row)

if worst_fit > D(2) ** -60 or worst_ulp > 0.61:
    sys.exit(f"fit {float(worst_fit):.3e} (relative), evaluation {worst_ulp:.3f} ulp: too far")
print(f"# largest fit error {float(worst_fit):.2e} (relative), evaluation {worst_ulp:.3f} ulp", file=sys.stderr)

print("//! FDC's static pressure as piecewise polynomials of the altitude, written by")
print("//! `tools/fdc_pressure_table.py` (decimal arithmetic at 60 digits, each coefficient rounded to")
print("//! the nearest double). Do not edit by hand.")
print()
print(f"/// Centre of row 0 (m); row k is centred at FIRST_CENTRE + {WIDTH} k.")
print(f"pub(super) const FIRST_CENTRE: f64 = {FIRST_CENTRE};")
print("/// Distance between the rows' centres (m).")
print(f"pub(super) const WIDTH: f64 = {WIDTH};")
print()
print("/// A row, one cache line: ps(Hk + d) ≈ c₀ + c₁ d + … + c₆ d⁶ (Pa, d in m, |d| ≤ 190), as")
print("/// [c₀ high, c₀ low, c₁, …, c₆] (c₀ in two doubles, c₀ high + c₀ low).")
print("#[repr(C, align(64))]")
print("pub(super) struct Row(pub(super) [f64; 8]);")
print()
print("#[rustfmt::skip]")
print(f"pub(super) static ROWS: [Row; {ROWS}] = [")
for row in rows:
    vals = ", ".join(f"f64::from_bits(0x{bits(v):016x})" for v in row)
    print(f"    Row([{vals}]),")
print("];")
