#!/usr/bin/env python3
"""Crops the rviz panel yamabico_leg/LegPanel out of a screenshot and checks it (scripts/ros_demo).

  panel_screenshot.py SCREENSHOT OUT.png RVIZ_LOG...

SCREENSHOT: a picture of the whole screen (xwd or PNG); RVIZ_LOG: rviz's stdout with the panel's
DEBUG line "LegPanel geometry: panel=x,y,w,h ... replies=x,y,w,h" (logger
ros.yamabico_leg.leg_panel), the last one counts. Writes the panel alone into OUT.png and exits 0
when it is drawn: more than 20 colours, and text (dark pixels) in its reply list. Prints what it
found; exit 1 otherwise.
"""
import re
import subprocess
import sys

CONVERT = "/usr/bin/convert"  # /usr/local/bin/convert may be a stand-in
GEOMETRY = re.compile(r"LegPanel geometry: panel=(\d+),(\d+),(\d+),(\d+) .*replies=(\d+),(\d+),"
                      r"(\d+),(\d+)")


def main(argv):
    if len(argv) < 4:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    screenshot, out, logs = argv[1], argv[2], argv[3:]
    found = None
    for log in logs:
        with open(log, errors="replace") as f:
            for m in GEOMETRY.finditer(f.read()):
                found = [int(v) for v in m.groups()]
    if not found:
        print("panel_screenshot: no 'LegPanel geometry' line in %s: the panel was not shown"
              % " ".join(logs), file=sys.stderr)
        return 1
    px, py, pw, ph, rx, ry, rw, rh = found
    subprocess.check_call([CONVERT, screenshot, "-crop", "%dx%d+%d+%d" % (pw, ph, px, py),
                           "+repage", out])
    # The reply list, relative to the crop, as raw RGB.
    raw = subprocess.check_output([CONVERT, out, "-crop",
                                   "%dx%d+%d+%d" % (rw, rh, rx - px, ry - py), "+repage",
                                   "-depth", "8", "rgb:-"])
    colours = int(subprocess.check_output([CONVERT, out, "-format", "%k", "info:"]).strip())
    dark = sum(1 for i in range(0, len(raw) - 2, 3) if raw[i] + raw[i + 1] + raw[i + 2] < 300)
    print("panel_screenshot: %s: the panel %dx%d at %d,%d, %d colours, %d text pixels in its "
          "reply list" % (out, pw, ph, px, py, colours, dark))
    if colours <= 20:
        print("panel_screenshot: the panel is blank", file=sys.stderr)
        return 1
    if dark < 200:
        print("panel_screenshot: the panel lists no replies", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
