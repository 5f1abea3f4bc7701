#!/usr/bin/env python3
"""Render a Meshcat HTML replay to a PNG in headless Chromium, optionally at a replay time.

    python scripts/screenshot_replay.py out/carry.html out/carry.png --time 6.5

`--time S` pauses the animation at S seconds (clamped to its length): a copy of the page
gets a small script that waits for the recording to load, then calls Meshcat's
`viewer.animator.pause()` and `seek(S)`. Without it the page plays from the start for the
virtual-time budget, as in a browser. Needs Debian's `chromium` (apt-get install -y chromium).
"""

import argparse
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

SEEK_SCRIPT = """<script>
(function seekWhenLoaded() {
  if (viewer.animator.actions.length === 0) { setTimeout(seekWhenLoaded, 50); return; }
  viewer.animator.pause();
  viewer.animator.seek(%f);
})();
</script>
"""
CHROMIUM_FLAGS = [
    "--headless", "--no-sandbox", "--enable-unsafe-swiftshader", "--use-angle=swiftshader",
    "--disable-quic", "--no-first-run", "--disable-background-networking",
    "--disable-component-update", "--disable-sync", "--hide-scrollbars",
]


def with_seek(html: str, time_s: float) -> str:
    """`html` with the script pausing its animation at `time_s` (s) before `</body>`."""
    end = html.rfind("</body>")
    if end < 0:
        raise ValueError("no </body> in the HTML: not a Meshcat replay")
    return html[:end] + SEEK_SCRIPT % time_s + html[end:]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("html", type=Path, help="a Meshcat static HTML replay")
    parser.add_argument("png", type=Path, help="the screenshot to write")
    parser.add_argument("--time", type=float, help="replay time to show (s)")
    parser.add_argument("--size", default="1280,800", help="window width,height (px)")
    parser.add_argument("--budget-ms", type=int, default=20000,
                        help="virtual time the page gets to load and draw (ms)")
    args = parser.parse_args()
    chromium = shutil.which("chromium")
    if chromium is None:
        print("screenshot_replay: error: chromium is missing (apt-get install -y chromium)",
              file=sys.stderr)
        return 2
    if not args.html.is_file():
        print(f"screenshot_replay: error: no file {args.html}", file=sys.stderr)
        return 2
    png = args.png.resolve()
    png.unlink(missing_ok=True)
    with tempfile.TemporaryDirectory() as scratch:
        page = args.html.resolve()
        if args.time is not None:
            page = Path(scratch) / "replay.html"
            page.write_text(with_seek(args.html.read_text(), args.time))
        subprocess.run([chromium, *CHROMIUM_FLAGS, f"--user-data-dir={scratch}/profile",
                        f"--window-size={args.size}", f"--virtual-time-budget={args.budget_ms}",
                        f"--screenshot={png}", page.as_uri()],
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=300)
    if not png.is_file():
        print("screenshot_replay: error: chromium wrote no screenshot", file=sys.stderr)
        return 1
    print(png)
    return 0


if __name__ == "__main__":
    sys.exit(main())
