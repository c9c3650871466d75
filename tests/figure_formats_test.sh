#!/usr/bin/env bash
# figure_formats_test.sh TAXIS: `taxis figure` by extension. A PDF holds
# the caption as text (pdftotext reads it back, Greek letters and all); an
# SVG holds it as a <text> element and the panels as embedded PNGs of their
# own size; --dpi N writes round(N / 0.0254) pixels per metre into a PNG's
# pHYs chunk (300 dpi: 11811), as figure.dpi does for a run's figure.png,
# and sets the text in 9-point type (300 dpi: 38 px); an unknown extension
# exits 2 with nothing written.
set -u
taxis=${1:?usage: figure_formats_test.sh TAXIS}
t=$(mktemp -d "${TMPDIR:-/tmp}/taxis-figfmt.XXXXXX")
trap 'rm -rf "$t"' EXIT
cd "$t" || exit 1
fail=0
check() { if eval "$1"; then echo "ok: $2"; else echo "FAIL: $2"; fail=1; fi; }

printf 'agents:\n  count: 200\n  h_min: 0.12\ntime:\n  steps: 6\nrender:\n  width: 96\n  height: 96\n  every: 3\nvideo:\n  enabled: false\nfigure:\n  steps: [0, 6]\n' > s.yaml
"$taxis" run s.yaml --out run --quiet --set figure.dpi=300 || { echo "FAIL: the run"; exit 1; }
cap='χ=1 ρ λ ν & <b>'

# pHYs of a PNG: "X Y UNIT", or "none"
phys() {
  python3 - "$1" <<'EOF'
import struct, sys
d = open(sys.argv[1], 'rb').read()
i = d.find(b'pHYs', 8, d.find(b'IDAT'))
print('none' if i < 0 else '%d %d %d' % struct.unpack('>IIB', d[i + 4:i + 13]))
EOF
}
check "[ \"$(phys run/figure.png)\" = '11811 11811 1' ]" "figure.dpi = 300: the run's figure.png says 11811 px/m"
"$taxis" figure a.png run --dpi 300 && "$taxis" figure b.png run
check "[ \"$(phys a.png)\" = '11811 11811 1' ]" "--dpi 300: pHYs 11811 px/m"
check "[ \"$(phys b.png)\" = none ]" "no --dpi: no pHYs"
check "cmp -s a.png run/figure.png" "--dpi 300 gives the bytes of the run's figure.dpi = 300 montage"

"$taxis" figure f.pdf run --caption "$cap"
check "[ -s f.pdf ] && pdftotext f.pdf - | grep -qF -- \"$cap\"" "PDF: the caption is text, symbols included"
check "pdftotext f.pdf - | grep -qF '(b) step 6'" "PDF: the panel labels are text"

"$taxis" figure f.svg run --caption "$cap" --dpi 300
python3 - f.svg "$cap" <<'EOF' || fail=1
import base64, struct, sys
import xml.etree.ElementTree as ET
ns = {'s': 'http://www.w3.org/2000/svg'}
root = ET.parse(sys.argv[1]).getroot()
texts = [e.text for e in root.findall('s:text', ns)]
ok = True
def check(c, what):
    global ok
    print(('ok: ' if c else 'FAIL: ') + what)
    ok = ok and c
check(sys.argv[2] in texts, 'SVG: the caption is a <text> element')
check(any(t and t.startswith('(a)  step 0') for t in texts), 'SVG: the panel labels are <text> elements')
sizes = root.findall('s:text', ns)[0].get('font-size')
check(sizes == '38', 'SVG at 300 dpi: 9-point text is 38 px (%s)' % sizes)
w = float(root.get('width').rstrip('pt')); vb = float(root.get('viewBox').split()[2])
check(abs(w - vb * 72 / 300) < 0.01, 'SVG at 300 dpi: the page is its pixels at 72/300 pt')
panels = []
for im in root.findall('s:image', ns):
    png = base64.b64decode(im.get('{http://www.w3.org/1999/xlink}href').split(',', 1)[1])
    panels.append((png[:8] == b'\x89PNG\r\n\x1a\n',) + struct.unpack('>II', png[16:24]))
check(panels.count((True, 96, 96)) == 2, 'SVG: two panels embedded as 96 x 96 PNGs (%s)' % panels)
sys.exit(0 if ok else 1)
EOF

"$taxis" figure f.tif run 2> e.txt; rc=$?
check "[ $rc -eq 2 ] && [ ! -e f.tif ] && grep -q 'must end in .png, .pdf or .svg' e.txt" "an unknown extension: exit 2, nothing written"
check "[ -z \"\$(ls | grep '\.tmp$')\" ]" "no temporary file left"
exit $fail
