#!/usr/bin/env bash
# The desktop app built for the browser (README, "Web"; docs/gui.md, "In the browser").
#
#   scripts/web.sh build         build into target/page/ (index.html, sinar_gui.js, sinar_gui_bg.wasm)
#   scripts/web.sh serve [PORT]  build, then serve target/page/ at http://127.0.0.1:PORT/ (8080)
#
# Needs the wasm32-unknown-unknown target (`rustup target add wasm32-unknown-unknown`) and
# wasm-bindgen-cli of exactly the wasm-bindgen version in Cargo.lock (the script says which).
# wasm-opt (binaryen) shrinks the module further when it is on the PATH.
set -euo pipefail
cd "$(dirname "$0")/.."

out=target/page
profile=web

wasm_bindgen_version() {
  awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock
}

build() {
  if ! rustup target list --installed 2>/dev/null | grep -qx wasm32-unknown-unknown \
    && ! rustc --print target-libdir --target wasm32-unknown-unknown >/dev/null 2>&1; then
    echo "web.sh: the wasm32-unknown-unknown target is missing: rustup target add wasm32-unknown-unknown" >&2
    exit 1
  fi
  local want have
  want="$(wasm_bindgen_version)"
  have="$(wasm-bindgen --version 2>/dev/null | awk '{print $2}' || true)"
  if [ "$have" != "$want" ]; then
    echo "web.sh: wasm-bindgen-cli $want is needed (found '${have:-none}'): cargo install wasm-bindgen-cli --version $want" >&2
    exit 1
  fi
  # A cdylib only for this build: the native builds of sinar-gui stay an rlib.
  cargo rustc -p sinar-gui --lib --crate-type cdylib --target wasm32-unknown-unknown --profile "$profile"
  mkdir -p "$out"
  wasm-bindgen --target web --no-typescript --out-dir "$out" \
    "target/wasm32-unknown-unknown/$profile/sinar_gui.wasm"
  local opt_version
  opt_version="$(wasm-opt --version 2>/dev/null | grep -o '[0-9]\+' | head -n 1 || true)"
  if [ -n "$opt_version" ] && [ "$opt_version" -lt 116 ]; then
    # Debian 12's wasm-opt 108 writes a module whose function table the browser refuses
    # ("WebAssembly.Table.set(): Argument 1 is invalid for table").
    echo "web.sh: wasm-opt $opt_version is too old to optimise this module (116 or later needed); skipped" >&2
  elif [ -n "$opt_version" ]; then
    # The features rustc enables for this target by default; a wasm-opt that cannot read the
    # module leaves it as it is.
    if wasm-opt -O2 --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext \
      --enable-mutable-globals --enable-reference-types --enable-multivalue \
      "$out/sinar_gui_bg.wasm" -o "$out/sinar_gui_bg.opt.wasm"; then
      mv "$out/sinar_gui_bg.opt.wasm" "$out/sinar_gui_bg.wasm"
    else
      echo "web.sh: wasm-opt could not optimise the module; it is kept as wasm-bindgen wrote it" >&2
      rm -f "$out/sinar_gui_bg.opt.wasm"
    fi
  fi
  cp crates/sinar-gui/web/index.html "$out/index.html"
  echo "web.sh: built $out/ ($(wc -c <"$out/sinar_gui_bg.wasm") bytes of wasm)"
}

case "${1:-}" in
  build) build ;;
  serve)
    build
    port="${2:-8080}"
    echo "web.sh: serving http://127.0.0.1:$port/ (Ctrl-C stops)"
    exec python3 -m http.server "$port" --bind 127.0.0.1 --directory "$out"
    ;;
  *)
    echo "usage: scripts/web.sh build | serve [PORT]" >&2
    exit 2
    ;;
esac
