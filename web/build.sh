#!/usr/bin/env bash
# Builds the static web page into dist/ from the top-level index.html — the page definition
# `trunk serve` / `trunk build --release` read too (Trunk.toml) — without installing Trunk:
#   1. cargo: the app for wasm32-unknown-unknown, with the profile of index.html's
#      `<link data-trunk rel="rust" data-cargo-profile=…>` (`web`: LTO, one codegen unit; opt-level
#      3 for the crates the frame time goes to, z for the rest: see Cargo.toml; the SIMD rustflag
#      is in .cargo/config.toml);
#   2. wasm-bindgen (the CLI whose version equals Cargo.lock's wasm-bindgen) generates the JS glue;
#   3. binaryen's wasm-opt 116 (npm package `binaryen`, installed by `npm ci` in web/) shrinks it,
#      at the link's `data-wasm-opt` level with its `data-wasm-opt-params`;
#   4. index.html with its two data-trunk links replaced as Trunk replaces them (the favicon; the
#      content-hashed module's preloads and a loader calling web/initializer.mjs).
#
#   bash web/build.sh              then serve dist/, e.g. `python3 -m http.server -d dist 8080`
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
out="$root/dist"
target_dir="${CARGO_TARGET_DIR:-$root/target}"
page="$root/index.html"

# one attribute of index.html's `<link data-trunk rel="rust" …>` (empty when absent)
rust_link=$(grep -m1 'data-trunk rel="rust"' "$page") || { echo "web/build.sh: index.html has no <link data-trunk rel=\"rust\">"; exit 1; }
attr() { sed -n "s/.* $1=\"\([^\"]*\)\".*/\1/p" <<<"$rust_link"; }
profile=$(attr data-cargo-profile)
bin=$(attr data-bin)
opt_level=$(attr data-wasm-opt)
opt_params=$(attr data-wasm-opt-params)
initializer=$(attr data-initializer)
[ -n "$profile" ] && [ -n "$bin" ] && [ -n "$initializer" ] || {
  echo "web/build.sh: index.html's rust link needs data-bin, data-cargo-profile and data-initializer"; exit 1; }

cargo build --profile "$profile" --target wasm32-unknown-unknown --bin "$bin"
raw="$target_dir/wasm32-unknown-unknown/$profile/$bin.wasm"

stage=$(mktemp -d)
trap 'rm -rf "$stage"' EXIT
wasm-bindgen --target web --no-typescript --out-dir "$stage" --out-name "$bin" "$raw"

if [ ! -x web/node_modules/.bin/wasm-opt ]; then
  (cd web && npm ci --no-audit --no-fund)
fi
wasm_opt=web/node_modules/.bin/wasm-opt
"$wasm_opt" --version | grep -q 'version 116 ' || { echo "web/build.sh: wasm-opt must be binaryen 116 (web/package.json)"; exit 1; }
if [ "${MEASBOT_WASM_OPT:-1}" = 0 ] || [ "$opt_level" = 0 ]; then
  # quick local iterations only: the unoptimised module (CI always optimises)
  cp "$stage/${bin}_bg.wasm" "$stage/${bin}_opt.wasm"
else
  # shellcheck disable=SC2086 # the parameters are words
  "$wasm_opt" "-O${opt_level}" $opt_params "$stage/${bin}_bg.wasm" -o "$stage/${bin}_opt.wasm"
fi

rm -rf "$out" && mkdir -p "$out"
hash=$(cat "$stage/${bin}_opt.wasm" "$stage/$bin.js" "$initializer" | sha256sum | cut -c1-16)
js="$bin-$hash.js"
wasm="$bin-${hash}_bg.wasm"
init_js="initializer-$hash.mjs"
cp "$stage/$bin.js" "$out/$js"
cp "$stage/${bin}_opt.wasm" "$out/$wasm"
cp "$initializer" "$out/$init_js"
icon=$(sed -n 's/.*<link data-trunk rel="icon" href="\([^"]*\)".*/\1/p' "$page")
cp "$icon" "$out/$(basename "$icon")"
loader="<link rel=\"modulepreload\" href=\"./$js\" />\n  <link rel=\"preload\" href=\"./$wasm\" as=\"fetch\" type=\"application/wasm\" crossorigin />\n  <script type=\"module\">\n    import init from './$js';\n    import initializer from './$init_js';\n    const i = initializer();\n    i.onStart();\n    init({ module_or_path: './$wasm' }).then((w) => i.onSuccess(w), (e) => i.onFailure(e)).finally(() => i.onComplete());\n  </script>"
sed -e "s|^\( *\)<link data-trunk rel=\"rust\".*|\1$loader|" \
    -e "s|<link data-trunk rel=\"icon\" href=\"[^\"]*\"|<link rel=\"icon\" href=\"$(basename "$icon")\"|" \
    "$page" > "$out/index.html"
grep -q '<link data-trunk' "$out/index.html" && { echo "web/build.sh: a data-trunk link of index.html was not replaced"; exit 1; }
echo "web/build.sh: $out/$wasm $(stat -c %s "$out/$wasm") bytes"
