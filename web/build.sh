#!/usr/bin/env bash
# Builds the static web page into dist/ (what Trunk did, in four steps and without installing Trunk):
#   1. cargo: the app for wasm32-unknown-unknown, profile `web` (LTO, one codegen unit; opt-level 3
#      for the crates the frame time goes to, z for the rest: see Cargo.toml);
#   2. wasm-bindgen (the CLI whose version equals Cargo.lock's wasm-bindgen) generates the JS glue;
#   3. binaryen's wasm-opt 116 (npm package `binaryen`, installed by `npm ci` in web/) shrinks it;
#   4. index.html, with content-hashed file names, and the favicon.
#
#   bash web/build.sh              then serve dist/, e.g. `python3 -m http.server -d dist 8080`
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
out="$root/dist"
target_dir="${CARGO_TARGET_DIR:-$root/target}"

cargo build --profile web --target wasm32-unknown-unknown --bin measbot
raw="$target_dir/wasm32-unknown-unknown/web/measbot.wasm"

stage=$(mktemp -d)
trap 'rm -rf "$stage"' EXIT
wasm-bindgen --target web --no-typescript --out-dir "$stage" --out-name measbot "$raw"

if [ ! -x web/node_modules/.bin/wasm-opt ]; then
  (cd web && npm ci --no-audit --no-fund)
fi
wasm_opt=web/node_modules/.bin/wasm-opt
"$wasm_opt" --version | grep -q 'version 116 ' || { echo "web/build.sh: wasm-opt must be binaryen 116 (web/package.json)"; exit 1; }
# the features wasm-bindgen's output and the SIMD glyph rasterizer use
if [ "${MEASBOT_WASM_OPT:-1}" = 0 ]; then
  # quick local iterations only: the unoptimised module (CI always optimises)
  cp "$stage/measbot_bg.wasm" "$stage/measbot_opt.wasm"
else
"$wasm_opt" -Oz --enable-reference-types --enable-bulk-memory --enable-simd \
  --enable-nontrapping-float-to-int --enable-sign-ext --enable-mutable-globals --enable-multivalue \
  "$stage/measbot_bg.wasm" -o "$stage/measbot_opt.wasm"
fi

rm -rf "$out" && mkdir -p "$out"
hash=$(cat "$stage/measbot_opt.wasm" "$stage/measbot.js" | sha256sum | cut -c1-16)
js="measbot-$hash.js"
wasm="measbot-${hash}_bg.wasm"
cp "$stage/measbot.js" "$out/$js"
cp "$stage/measbot_opt.wasm" "$out/$wasm"
cp assets/favicon.png "$out/favicon.png"
sed -e "s/@JS@/$js/g" -e "s/@WASM@/$wasm/g" web/index.html > "$out/index.html"
echo "web/build.sh: $out/$wasm $(stat -c %s "$out/$wasm") bytes"
