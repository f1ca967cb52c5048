#!/bin/sh
# The README's figures, drawn from the shipped certificates alone (certify plot; matplotlib is the
# optional extra: pip install -e '.[plot]').  Run from anywhere:
#
#     sh docs/make_figures.sh            # PYTHON=/path/to/python to choose the interpreter
#
# Same certificates, same bytes: the figures are reproducible (fixed style, no dates).
set -eu
cd "$(dirname "$0")/.."
PY="${PYTHON:-.venv/bin/python}"
[ -x "$PY" ] || PY=python3
OUT=docs/figures
mkdir -p "$OUT"
plot() { "$PY" -m certify.plot "$@"; }   # the same as `certify plot ...`

plot certificates/novara-romani/N005.json --kind charmap -o "$OUT/novara-romani-N005-charmap.png"
plot certificates/li-ma-bao/N007.json --kind spectrum -o "$OUT/li-ma-bao-N007-spectrum.png"
plot certificates/deng-ma/N045.json --kind quadtree --patch 2,0 -o "$OUT/deng-ma-N045-quadtree-2-0.png"
plot certificates/li-ma-bao certificates/deng-ma certificates/novara-romani --kind trends \
     -o "$OUT/archive-trends.png"
ls -l "$OUT"
# the family showcase (certify family proves the intervals first; the figure draws them)
"$PY" -m certify.cli family --scheme novara-romani --mode 2 --t=-1/4..1/32 --N 5..20 \
     --figure "$OUT/family-novara-romani-mode2.png" > /dev/null
"$PY" -m certify.cli family --scheme schemes/families/novara-romani-t.toml --N 5..20 \
     --figure "$OUT/family-novara-romani-t.png" > /dev/null
"$PY" -m certify.cli family --scheme schemes/families/novara-romani-mode1.toml --N 5..12 \
     --figure "$OUT/family-novara-romani-mode1.png" > /dev/null
"$PY" -m certify.cli family --scheme schemes/families/novara-romani-transfer.toml --N 5..20 \
     --figure "$OUT/family-novara-romani-transfer.png" > /dev/null
"$PY" -m certify.cli family --scheme schemes/families/novara-romani-modes2-3-box.toml --N 9 \
     --figure "$OUT/family-novara-romani-modes2-3-box.png" > /dev/null
