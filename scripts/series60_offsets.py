#!/usr/bin/env python3
"""Print the `[geometry]` table of the Series 60 parent form CB = 0.60 (model 4210W) at a chosen
length, from the published offsets: Todd, F. H., "Series 60: Methodical Experiments with Models
of Single-Screw Merchant Ships", DTMB Report 1712, 1963, Table 3 (offsets of the 0.60 parent),
also reproduced in Kim and Jenkins, DTNSRDC/SPD-1013-01, 1981, Table 2.

The source gives shape only: half-breadths as fractions of the midship half-breadth at the same
waterline (MAX_HB, the midship section, as fractions of B/2), at stations 0 (FP) to 20 (AP) and
waterlines as fractions of the design draught T (the first column is the tangent line of the flat
of bottom, read at the base line). With the published L/B = 7.5 and B/T = 2.5 this prints x from
the aft perpendicular, z above the base line and half-breadths in m, rounded to 0.1 mm.
Usage: series60_offsets.py LPP_M [LAST_HEEL_DEG FIT_DEGREE]."""
import sys

STATIONS = [0, 0.5, 1, 1.5, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 18.5, 19,
            19.5, 20]
WATERLINES = [0.0, 0.075, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5]
MAX_HB = [0.710, 0.866, 0.985, 1.000, 1.000, 1.000, 1.000, 1.000]
# Rows station 0 (FP) to 20 (AP); columns the waterlines above. Station 8 at the base line:
# 0.831 (three of four transcriptions; one reads 0.810).
OFFSETS = """
0.000 0.000 0.000 0.000 0.000 0.000 0.020 0.042
0.009 0.032 0.042 0.041 0.043 0.051 0.076 0.120
0.013 0.064 0.082 0.087 0.090 0.102 0.133 0.198
0.019 0.095 0.126 0.141 0.148 0.160 0.195 0.278
0.024 0.127 0.178 0.204 0.213 0.228 0.270 0.360
0.055 0.196 0.294 0.346 0.368 0.391 0.440 0.531
0.134 0.314 0.436 0.502 0.535 0.562 0.607 0.683
0.275 0.466 0.589 0.660 0.691 0.718 0.754 0.804
0.469 0.630 0.733 0.802 0.824 0.841 0.862 0.889
0.666 0.779 0.854 0.906 0.917 0.926 0.936 0.946
0.831 0.898 0.935 0.971 0.977 0.979 0.981 0.982
0.945 0.964 0.979 0.996 1.000 1.000 1.000 1.000
1.000 1.000 1.000 1.000 1.000 1.000 1.000 1.000
0.965 0.982 0.990 1.000 1.000 1.000 1.000 1.000
0.882 0.922 0.958 0.994 1.000 1.000 1.000 1.000
0.767 0.826 0.892 0.962 0.987 0.994 0.997 1.000
0.622 0.701 0.781 0.884 0.943 0.975 0.990 0.999
0.463 0.560 0.639 0.754 0.857 0.937 0.977 0.994
0.309 0.413 0.483 0.592 0.728 0.857 0.933 0.975
0.168 0.267 0.330 0.413 0.541 0.725 0.844 0.924
0.065 0.152 0.193 0.236 0.321 0.536 0.709 0.834
0.032 0.102 0.130 0.156 0.216 0.425 0.626 0.769
0.014 0.058 0.076 0.085 0.116 0.308 0.530 0.686
0.010 0.020 0.020 0.022 0.033 0.193 0.418 0.579
0.000 0.000 0.000 0.000 0.000 0.082 0.270 0.420
"""

L = float(sys.argv[1])
B = L / 7.5
T = B / 2.5
rows = [[float(v) for v in line.split()] for line in OFFSETS.strip().splitlines()]
assert len(rows) == len(STATIONS) and all(len(r) == len(WATERLINES) for r in rows)

def fmt(v):
    t = f"{v:.4f}".rstrip("0")
    return t + "0" if t.endswith(".") else t

# x from the aft perpendicular: station s lies (20 - s) / 20 L forward of it.
order = list(reversed(range(len(STATIONS))))
xs = [(20 - STATIONS[i]) / 20 * L for i in order]
zs = [w * T for w in WATERLINES]
print("[geometry]")
if len(sys.argv) > 3:
    print(f"# KN / GZ computed at these heels, fitted to degree {sys.argv[3]}.")
    print("heel_deg = [" + ", ".join(f'{h}.0' for h in range(0, int(sys.argv[2]) + 5, 5)) + "]")
    print(f"fit_degree = {sys.argv[3]}")
print("stations_m = [" + ", ".join(fmt(x) for x in xs) + "]")
print("waterlines_m = [" + ", ".join(fmt(z) for z in zs) + "]")
print("half_breadths_m = [")
for i, x in zip(order, xs):
    hb = [rows[i][j] * MAX_HB[j] * B / 2 for j in range(len(WATERLINES))]
    print("    [" + ", ".join(fmt(y) for y in hb) + f"],  # x = {fmt(x)} m (station {STATIONS[i]:g})")
print("]")
