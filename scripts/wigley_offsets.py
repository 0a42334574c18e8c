#!/usr/bin/env python3
"""Print the `[geometry]` table of a Wigley hull (the analytic test form of Wigley 1934):
y = (B/2) (1 - (2x/L - 1)^2) (1 - ((T - z)/T)^2) below the design waterline z = T, wall-sided
above it up to the deck. Usage: wigley_offsets.py L B T D STATIONS WATERLINES_BELOW_T."""
import sys

L, B, T, D = (float(a) for a in sys.argv[1:5])
ns, nw = int(sys.argv[5]), int(sys.argv[6])
xs = [L * i / (ns - 1) for i in range(ns)]
zs = [T * j / (nw - 1) for j in range(nw)]
zs += [z for z in (T + 1.0, T + 2.0, D) if T < z <= D and z not in zs]
zs = sorted(set(zs))

def y(x, z):
    xi = 2.0 * x / L - 1.0
    zeta = max(T - z, 0.0) / T
    return 0.5 * B * (1.0 - xi * xi) * (1.0 - zeta * zeta)

def fmt(v):
    t = f"{v:.4f}".rstrip("0")
    return t + "0" if t.endswith(".") else t

print("[geometry]")
print("stations_m = [" + ", ".join(fmt(x) for x in xs) + "]")
print("waterlines_m = [" + ", ".join(fmt(z) for z in zs) + "]")
print("half_breadths_m = [")
for x in xs:
    print("    [" + ", ".join(fmt(y(x, z)) for z in zs) + f"],  # x = {fmt(x)} m")
print("]")
