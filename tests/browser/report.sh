#!/usr/bin/env bash
# Renders report.html of two small assessments, one in regular waves and one in a spectral sea
# (with its survival-probability maps), in a real headless browser (Chromium from the system
# packages) to a PNG screenshot and to PDF, and checks that each screenshot is not blank (at
# least 50 distinct colours: text, tables and the embedded pictures) and that each PDF has
# pages. Skips, with a message saying why, where Chromium cannot be installed.
#   bash tests/browser/report.sh [OUT_DIR]      (from the repository root; .ci/run calls it)
set -euo pipefail
cd "$(dirname "$0")/../.."
out="${1:-$(mktemp -d)}"
mkdir -p "$out"

browser=""
for b in chromium chromium-browser google-chrome; do
    if command -v "$b" > /dev/null; then browser="$b"; break; fi
done
if [ -z "$browser" ]; then
    if [ "$(id -u)" = 0 ] && command -v apt-get > /dev/null; then
        echo "installing chromium (apt-get)"
        if ! { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium > /dev/null; }; then
            echo "SKIP: the report was not rendered in a browser: apt-get could not install chromium"
            exit 0
        fi
        browser=chromium
    else
        echo "SKIP: the report was not rendered in a browser: no chromium, and not root with apt-get to install it"
        exit 0
    fi
fi

cargo run --release --quiet -- assess ships/coaster45.toml --grid 40 --duration 200 --set hull.kg_m=2.95 \
    --out "$out/assess" --quiet > /dev/null
cargo run --release --quiet -- assess ships/coaster52_jonswap.toml --grid 16 --duration 60 --heights 0,2,4 \
    --out "$out/sea" --quiet > /dev/null
# The spectral report holds the sea's statistics and one embedded map per positive Hs.
grep -q '<h3>Irregular sea</h3>' "$out/sea/report.html"
test "$(grep -o 'alt="survival probability at Hs = ' "$out/sea/report.html" | wc -l)" -eq 2

flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run
       --disable-background-networking --disable-component-update --disable-sync
       --hide-scrollbars)

# check SCREENSHOT.png REPORT.pdf: not blank, and pages.
check() {
    python3 - "$1" "$2" <<'PY'
import struct, sys, zlib

def pixels(path):
    """RGB(A) rows of an 8-bit PNG (Chromium's screenshots), decoded with zlib alone."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, w, h, ctype = 8, b"", 0, 0, 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, ctype = struct.unpack(">IIBB", body[:10])
            assert depth == 8, f"bit depth {depth}"
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    bpp = {2: 3, 6: 4}[ctype]
    raw = zlib.decompress(idat)
    stride = w * bpp
    prev = bytearray(stride)
    rows = []
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if f == 1: line[i] = (line[i] + a) & 255
            elif f == 2: line[i] = (line[i] + b) & 255
            elif f == 3: line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pr = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + pr) & 255
        rows.append(bytes(line))
        prev = line
    return w, h, bpp, rows

w, h, bpp, rows = pixels(sys.argv[1])
colours = set()
for row in rows[::4]:
    for x in range(0, w * bpp, bpp * 4):
        colours.add(row[x:x + 3])
pdf = open(sys.argv[2], "rb").read()
pages = pdf.count(b"/Type /Page") - pdf.count(b"/Type /Pages")
print(f"screenshot {w}x{h}: {len(colours)} distinct colours; pdf: {len(pdf)} bytes, {pages} pages")
assert len(colours) >= 50, "the screenshot is (nearly) blank"
assert pdf[:5] == b"%PDF-" and pages >= 3, "the PDF is missing or has too few pages"
PY
}

# The regular-wave report keeps its screenshot's name, report.png; the spectral one is report_sea.
for run in assess:report sea:report_sea; do
    report="$out/${run%%:*}/report.html"
    shot="$out/${run##*:}"
    test -s "$report"
    "$browser" "${flags[@]}" --user-data-dir="$(mktemp -d)" --window-size=1200,2400 \
        --screenshot="$shot.png" "file://$(realpath "$report")" > /dev/null 2>&1
    "$browser" "${flags[@]}" --user-data-dir="$(mktemp -d)" --no-pdf-header-footer \
        --print-to-pdf="$shot.pdf" "file://$(realpath "$report")" > /dev/null 2>&1
    check "$shot.png" "$shot.pdf"
    echo "report rendered: $shot.png, $shot.pdf"
done
