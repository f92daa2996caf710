#!/usr/bin/env python3
"""Writes tests/data/atmosphere/fdc_pressure.txt: altitudes h and FDC's exact static pressure
ps(h) (Python's decimal at 50 digits) as a pair of doubles hi + lo (hi the nearest double, lo
the rounded rest), for the accuracy test of `atmosphere::FdcAtmosphere`'s f64 pressure
(tests/tests/atmosphere.rs). Fixed seed: the file is reproducible.

    python3 tools/fdc_pressure_reference.py > tests/data/atmosphere/fdc_pressure.txt

FDC 1.3's troposphere (reference/beaver/README.md), with its constants as written:
T = 288.15 - 0.0065 h, g = 9.80665 (6371020 / (6371020 + h))^2,
ps = 101325 (T / 288.15)^(g / 1.86584).

Each line: h, hi, lo as the hexadecimal bit patterns of doubles. The altitudes: 3,000 uniform
over -1000 ... 11000 m; the ends of the range; the centres of the tabulated rows
(-812.5 + 375 k) and the half-way altitudes between them with their neighbours 1, 2 and 1000
ulp away; 200 altitudes within 1e-3 m of 0, and tiny and subnormal ones; 60 within 180 ... 187.5
m of the centres of rows 25-29 on either side, where the evaluation's error is largest; and the
three worst altitudes an independent review found (0.60 ulp: the last rounding a tie).
"""
import decimal
import math
import random
import struct
from decimal import Decimal as D

decimal.getcontext().prec = 50
rng = random.Random(20261218)


def bits(x):
    return struct.unpack("<Q", struct.pack("<d", x))[0]


def ps(h: D) -> D:
    # Written out again, not imported from tools/fdc_pressure_table.py: the table and its test
    # must not share a mistake.
    t = D("288.15") - D("0.0065") * h
    r = D(6371020)
    g = D("9.80665") * (r / (r + h)) ** 2
    return D(101325) * ((t / D("288.15")).ln() * (g / D("1.86584"))).exp()


def line(h: float):
    exact = ps(D(h))
    hi = float(exact)
    lo = float(exact - D(hi))
    print(f"{bits(h):016x} {bits(hi):016x} {bits(lo):016x}")


heights = [-1000.0, 11000.0, 0.0, -0.0]
heights += [rng.uniform(-1000.0, 11000.0) for _ in range(3000)]
for k in range(33):
    heights.append(-812.5 + 375.0 * k)
for k in range(32):
    half = -812.5 + 375.0 * k + 187.5
    x = half
    for n in (1, 2, 1000):
        heights += [x + n * math.ulp(x), x - n * math.ulp(x)]
    heights.append(half)
heights += [rng.uniform(-1e-3, 1e-3) for _ in range(200)]
heights += [1e-300, -1e-300, 5e-324, -5e-324, 2.2250738585072014e-308, 1e-20, -1e-20]
for k in range(25, 30):
    centre = -812.5 + 375.0 * k
    for _ in range(30):
        heights += [centre + rng.uniform(180.0, 187.5), centre - rng.uniform(180.0, 187.5)]
heights += [struct.unpack("<d", struct.pack("<Q", b))[0]
            for b in (0x40C11899F2B848BD, 0x40C11A55C3C3B213, 0x40C11899F2B8A2C7)]
for h in heights:
    if -1000.0 <= h <= 11000.0:
        line(h)
