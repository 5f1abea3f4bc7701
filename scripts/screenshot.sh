#!/usr/bin/env bash
# Render a Meshcat HTML replay to a PNG with headless Chromium: screenshot.sh REPLAY.html OUT.png
set -euo pipefail
html=$(realpath "$1")
out=$(realpath -m "$2")
command -v chromium >/dev/null || { echo "chromium is missing: apt-get install chromium" >&2; exit 2; }
profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT
chromium --headless --no-sandbox --enable-unsafe-swiftshader --use-angle=swiftshader \
  --disable-quic --no-first-run --disable-background-networking --disable-component-update \
  --disable-sync --user-data-dir="$profile" --window-size=1000,800 \
  --virtual-time-budget="${BUDGET_MS:-20000}" --screenshot="$out" "file://$html" 2>/dev/null
echo "$out"
