#!/usr/bin/env python3
"""Writes tests/data/power/reference.txt: points (x, y) and the exact x^y (Python's decimal at
50 digits) as a pair of doubles hi + lo (hi the nearest double, lo the rounded rest), for the
accuracy test of `math::power` (tests/tests/power.rs). Fixed seed: the file is reproducible.

    python3 tools/power_reference.py > tests/data/power/reference.txt

Each line: a label, then x, y, hi, lo as the hexadecimal bit patterns of doubles.
Labels: `fdc` (FDC's atmosphere: T/T0 and g(h)/1.86584 for h in -1000 ... 11000 m), `isa`
(the ISA 1976 layers' (Tb/T)^(g0/(R L)) over each layer), `near1` (x within 1e-15 ... 2^-5 of
1, y in -50 ... 50), `near1-wide` (the same x, |y ln x| <= 700), `ln` (the logarithm alone,
y = 0 and the exact ln x: the edges and centre of each of its 128 intervals, x near 1, and x
log-uniform over e^-700 ... e^700), `exp` (the exponential alone, the exact e^w in place of
x's: w uniform over -700 ... 700, near 0, and at and between the table's points) and `wide` (x log-uniform over 1e-300 ... 1e300, y such that
|y ln x| <= 700).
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

def line(label, x, y):
    exact = (D(y) * D(x).ln()).exp()
    hi = float(exact)
    lo = float(exact - D(hi))
    print(f"{label} {bits(x):016x} {bits(y):016x} {bits(hi):016x} {bits(lo):016x}")

T0, LAPSE, G0, R_E = 288.15, 0.0065, 9.80665, 6_371_020.0
for _ in range(1500):
    h = rng.uniform(-1000.0, 11000.0)
    t = T0 - LAPSE * h
    g = G0 * (R_E / (R_E + h)) ** 2
    line("fdc", t / T0, g / 1.86584)

# ISA 1976: (base height km, base temperature K, lapse K/m) of the layers to 84.852 km.
R = 287.05287
layers = [(0, 288.15, -0.0065), (11, 216.65, 0.0), (20, 216.65, 0.001), (32, 228.65, 0.0028),
          (47, 270.65, 0.0), (51, 270.65, -0.0028), (71, 214.65, -0.002), (84.852, 186.946, 0.0)]
for (hb, tb, lb), (hn, _, _) in zip(layers, layers[1:]):
    if lb == 0.0:
        continue
    for _ in range(300):
        dh = rng.uniform(0.0, (hn - hb) * 1000.0)
        t = tb + lb * dh
        line("isa", tb / t, G0 / (R * lb))

def near_one():
    """1 + u, |u| log-uniform over 1e-15 ... 2^-5 (the intervals about 1 of the logarithm)."""
    return 1.0 + rng.choice((-1.0, 1.0)) * 2.0 ** rng.uniform(-50.0, -5.0)

for _ in range(1000):
    line("near1", near_one(), rng.uniform(-50.0, 50.0))
for _ in range(500):
    x = near_one()
    ymax = 700.0 / abs(math.log(x))
    line("near1-wide", x, rng.uniform(-ymax, ymax))

def ln_line(x):
    exact = D(x).ln()
    hi = float(exact)
    lo = float(exact - D(hi))
    print(f"ln {bits(x):016x} {bits(0.0):016x} {bits(hi):016x} {bits(lo):016x}")

# The logarithm alone: every interval's edges and centre, near 1, and wide.
OFF = 0x3FF0000000000000 - (80 << 45) - (1 << 44)
for i in range(128):
    for b in (OFF + (i << 45), OFF + (i << 45) + (1 << 44), OFF + ((i + 1) << 45) - 1):
        ln_line(struct.unpack("<d", struct.pack("<Q", b))[0])
for _ in range(1000):
    x = near_one()
    if x != 1.0:
        ln_line(x)
for _ in range(1000):
    ln_line(math.exp(rng.uniform(-700.0, 700.0)))

# The exponential alone: w uniform over -700 ... 700, near 0, and at multiples of ln 2/128
# (the table's points) and halfway between them.
def exp_line(w):
    exact = D(w).exp()
    hi = float(exact)
    lo = float(exact - D(hi))
    print(f"exp {bits(w):016x} {bits(0.0):016x} {bits(hi):016x} {bits(lo):016x}")

for _ in range(1000):
    exp_line(rng.uniform(-700.0, 700.0))
for _ in range(500):
    exp_line(rng.choice((-1.0, 1.0)) * 2.0 ** rng.uniform(-60.0, 0.0))
for j in range(-300, 300):
    exp_line(float(D(j) / 2 * D(2).ln() / 128))

for _ in range(1500):
    x = math.exp(rng.uniform(-690.0, 690.0))
    lnx = math.log(x)
    ymax = 700.0 / abs(lnx) if lnx != 0.0 else 1e3
    line("wide", x, rng.uniform(-ymax, ymax))
