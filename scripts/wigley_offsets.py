#!/usr/bin/env python3
"""Print the `[geometry]` table of a Wigley hull (the analytic test form of Wigley 1934):
y = (B/2) (1 - (2x/L - 1)^2) (1 - ((T - z)/T)^2) below the design waterline z = T, wall-sided
above it up to the deck. Usage: wigley_offsets.py L B T D STATIONS WATERLINES_BELOW_T [LAST_HEEL_DEG FIT_DEGREE]."""
import sys

L, B, T, D = (float(a) for a in sys.argv[1:5])
ns, nw = int(sys.argv[5]), int(sys.argv[6])
xs = [L * i / (ns - 1) for i in range(ns)]
zs = [T * j / (nw - 1) for j in range(nw)]
zs += [z for z in (T + 1.0, T + 2.0, D) if T < z <= D and z not in zs]
zs = sorted(set(zs))

def y(i, z):
    # xi from the station index, so that mirrored stations give identical breadths.
    xi = (2 * i - (ns - 1)) / (ns - 1)
    zeta = max(T - z, 0.0) / T
    return 0.5 * B * (1.0 - xi * xi) * (1.0 - zeta * zeta)

def fmt(v):
    t = f"{v:.4f}".rstrip("0")
    return t + "0" if t.endswith(".") else t

print("[geometry]")
if len(sys.argv) > 8:
    print(f"# KN / GZ computed at these heels, fitted to degree {sys.argv[8]}.")
    print("heel_deg = [" + ", ".join(f'{h}.0' for h in range(0, int(sys.argv[7]) + 5, 5)) + "]")
    print(f"fit_degree = {sys.argv[8]}")
print("stations_m = [" + ", ".join(fmt(x) for x in xs) + "]")
print("waterlines_m = [" + ", ".join(fmt(z) for z in zs) + "]")
print("half_breadths_m = [")
for i, x in enumerate(xs):
    print("    [" + ", ".join(fmt(y(i, z)) for z in zs) + f"],  # x = {fmt(x)} m")
print("]")
