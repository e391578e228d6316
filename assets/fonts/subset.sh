#!/usr/bin/env bash
# Rebuilds assets/fonts/DejaVuSans-subset.ttf, the app's only font (egui's default fonts are not
# compiled in: the web build must stay small). Needs Debian's fonts-dejavu-core and fontTools
# (`pip install fonttools`). Coverage: ASCII, Latin-1, Latin Extended-A, the Greek letters, the
# lab's symbols (ẋ ẍ, super/subscripts, arrows, ∂ √ ∞ ≈ ≤ ≥ …), the shapes and keys egui draws as text,
# and U+FFFD. Hinting, ligatures and the MATH table are dropped; kerning and mark positioning stay;
# the copyright (name 0) and licence (name 13) records stay, as the Bitstream Vera licence asks.
# `cargo test -p measbot --test ui` fails if any text the app shows has no glyph here.
set -euo pipefail
cd "$(dirname "$0")"
ranges="U+0020-007E,U+00A0-017F,U+0300-0308,U+030A,U+030C,U+0327,U+0391-03C9,U+03D1,U+03D5,U+03F5,\
U+1E8B,U+1E8D,U+2010-2027,U+2030-203A,U+2070-209F,U+2126,U+2190-2199,U+21BA-21BB,U+21E7,\
U+2200-2213,U+2218-221E,U+2220,U+2227-222B,U+2234-2235,U+223C,U+2243,U+2245,U+2248,U+2260-2265,\
U+226A-226B,U+22C5,U+2303,U+2308-230B,U+2318,U+2325,U+25A0-25A1,U+25B2-25B3,U+25B6-25B7,\
U+25BC-25BD,U+25C0-25C1,U+25CB,U+25CF,U+25FB,U+2600,U+26A0,U+2713-2717,U+27F2-27F3,U+FFFD"
pyftsubset /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf --unicodes="$ranges" --no-hinting \
  --drop-tables+=MATH,FFTM --layout-features=kern,mark,mkmk,ccmp --name-IDs=0,1,2,3,4,5,6,13 \
  --output-file=DejaVuSans-subset.ttf
ls -l DejaVuSans-subset.ttf
