#!/usr/bin/env bash
# Regenerate tests/data/peer_c2_imo3_m0_*.txt: the safe masks of the independent C solver
# peer_c2 (its source named by PEER_C2_SRC; not part of this repository) on the canonical case of docs/method.md 12.1.
# Each file: 200 lines, one per rate row from the LOWEST rate up (peer's index order), each line
# 200 characters '0'/'1' over roll from lowest to highest.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
src="${PEER_C2_SRC:?set PEER_C2_SRC to the path of peer_c2.c}"
exe="$(mktemp -d)/peer_c2"
gcc -O3 -march=native -fopenmp "$src" -o "$exe" -lm
# The step capsize uses (docs/method.md, "Time step of forced basins"): forced, the largest step
# <= 0.1 s that divides the wave period 2 pi / 0.5254 s into whole steps (120); calm, 0.1 s.
for m0 in 1e6 0; do
    bin="$(mktemp)"
    if [ "$m0" = 0 ]; then dt=0.1; else dt="$(python3 -c 'import math; print(repr(2 * math.pi / 0.5254 / 120))')"; fi
    MASK_OUT="$bin" "$exe" 1.1e7 6.867e6 5.78e5 1.1e6 "$m0" 0.5254 -1.5 1.5 -0.8 0.8 200 200 2000 "$dt" \
        1.2155244750478769 0 0.44226 0 -0.29933
    python3 - "$bin" "$here/tests/data/peer_c2_imo3_m0_$m0.txt" <<'PY'
import sys
data = open(sys.argv[1], "rb").read()
assert len(data) == 40000
with open(sys.argv[2], "w") as f:
    for r in range(200):
        f.write("".join("1" if b else "0" for b in data[r * 200:(r + 1) * 200]) + "\n")
PY
    rm -f "$bin"
done
