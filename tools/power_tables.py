#!/usr/bin/env python3
"""Writes core-nostd/src/math/power_tables.rs: the tables of `math::power` (x^y for x > 0 in
f64), computed with Python's decimal module at 60 digits and rounded to the nearest double.

    python3 tools/power_tables.py > core-nostd/src/math/power_tables.rs

The logarithm's table: for each of the 128 intervals i of z in [OFF, 2 OFF) (z's bit pattern
minus OFF's, shifted right by 45; OFF puts 1 inside interval 80, 2^44 bit patterns from its
start), with c the interval's centre: invc = 1/c rounded; chi + clo = 1/invc (chi rounded,
clo the rounded rest); logc_hi + logc_lo = -ln(invc). Interval 80 takes c = 1 exactly, so that
ln x keeps its relative accuracy for x near 1 (r = z - 1, exact).
The exponential's table: for j in 0..128, s = 2^(j/128) rounded, its bit pattern less j << 45
(so that adding the integer n = 128 e + j shifted left by 45 gives the bits of 2^(n/128)), and
the relative tail (2^(j/128) - s)/s rounded.
"""
import decimal
import struct
from decimal import Decimal as D

decimal.getcontext().prec = 60

def bits(x: float) -> int:
    return struct.unpack("<Q", struct.pack("<d", x))[0]

def double(b: int) -> float:
    return struct.unpack("<d", struct.pack("<Q", b))[0]

def rd(x: D) -> float:
    """x rounded to the nearest double (via its exact decimal string)."""
    return float(x)

OFF = 0x3FF0000000000000 - (80 << 45) - (1 << 44)
N = 128
print("//! Tables of [`super::power`], written by `tools/power_tables.py` (decimal arithmetic at")
print("//! 60 digits, each value rounded to the nearest double). Do not edit by hand.")
print()
print(f"/// The logarithm's intervals of z in [{double(OFF)}, {2 * double(OFF)}): (1/c, chi, clo, ln c high,")
print("/// ln c low), c the interval's centre rounded through its reciprocal (chi + clo = 1/invc);")
print("/// 1 exactly for interval 80, which holds 1.")
print("#[rustfmt::skip]")
print(f"pub(super) const OFF: u64 = 0x{OFF:016x};")
print()
print("#[rustfmt::skip]")
print(f"pub(super) const LOG: [[f64; 5]; {N}] = [")
for i in range(N):
    a = D(double(OFF + (i << 45)))
    b = D(double(OFF + ((i + 1) << 45)))
    c = (a + b) / 2 if i != 80 else D(1)
    invc = rd(1 / c)
    recip = 1 / D(invc)
    chi = rd(recip)
    clo = rd(recip - D(chi))
    logc = -D(invc).ln()
    lhi = rd(logc)
    llo = rd(logc - D(lhi))
    vals = ", ".join(f"f64::from_bits(0x{bits(v):016x})" for v in (invc, chi, clo, lhi, llo))
    print(f"    [{vals}],")
print("];")
print()
print("/// 2^(j/128) for j in 0..128: (bits of its double less j << 45, relative tail).")
print("#[rustfmt::skip]")
print(f"pub(super) const EXP2: [(u64, f64); {N}] = [")
for j in range(N):
    v = D(2) ** (D(j) / N)
    s = rd(v)
    tail = rd((v - D(s)) / D(s))
    sb = (bits(s) - (j << 45)) & 0xFFFFFFFFFFFFFFFF
    print(f"    (0x{sb:016x}, f64::from_bits(0x{bits(tail):016x})),")
print("];")
