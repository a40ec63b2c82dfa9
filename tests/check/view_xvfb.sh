#!/bin/bash
# view_xvfb.sh - the live window (cmpack-sim --view) on a virtual X server (Xvfb, 1280x1024,
# black root), looked at from outside: the X server's own framebuffer (Xvfb -fbdir keeps it as
# an XWD file) read 2 s after the start. Checked properties, not a stored picture:
#   - the window has the sheet's size scaled to fit the screen (1280-40 x 1024-60), hand-derived
#     from the PNG sheet's size, from its first frame on (every frame the same size);
#   - the carpet (its colour, 40,125,60) fills the box the field's geometry gives: 4800 x 2700 mm
#     of wall outline (4200 x 2700 carpet, goals 300 mm deep) less the 15 mm half wall, centred in
#     a 5000 x 3300 mm view across the sheet's width, within 3 px: not blank, not cropped, not
#     offset;
#   - the camera panels under the field are drawn (many colours);
#   - the window keeps redrawing in a 4 s run at real time: at least one redraw a second. The
#     rate itself (the aim is 15 a second on an idle machine) is printed, not checked: it
#     measures the machine's load as much as the program, and speed is checked in benchmarks,
#     never by the clock in make test (a loaded machine gave 5-8 a second).
# One line per check ("ok NAME" / "FAIL NAME: why").
set -u
BUILD=${BUILD:-build}
SIM=$(pwd)/$BUILD/host/bin/cmpack-sim
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

if ! command -v xvfb-run >/dev/null 2>&1; then
  echo "FAIL view_xvfb: xvfb-run is missing (tools/bootstrap/bootstrap.sh view installs it)"
  exit 0
fi
# The sheet's size, from the header of a PNG sheet (IHDR: width and height, big-endian, at 16).
"$SIM" --duration 0.05 --quiet --out "$tmp/png" >/dev/null 2>&1
sheet=$(od -An -tu1 -j16 -N8 "$tmp/png/final.png" 2>/dev/null |
  awk '{ printf "%d %d", (($1 * 256 + $2) * 256 + $3) * 256 + $4, (($5 * 256 + $6) * 256 + $7) * 256 + $8 }')
if [ -z "$sheet" ]; then
  echo "FAIL view_xvfb: no PNG sheet to take the size from"
  exit 0
fi

mkdir -p "$tmp/fb"
# Screenshots: from the first one with anything on the screen, eight more 25 ms apart (the
# window's first frames: a window sized after it was shown came out cropped there; the first
# frame checked is the first whose window box the next one repeats, as a copy of the framebuffer
# taken while the X server paints the window shows only its painted part), and the one 2 s after
# the start.
CMPACK_VIEW_STATS=1 timeout 60 xvfb-run -a -s "-screen 0 1280x1024x24 -br -fbdir $tmp/fb" bash -c '
  "$1" --view --duration 4 --quiet >/dev/null 2>"$2/view.err" &
  sim=$!
  for i in $(seq 40); do
    sleep 0.05
    cp "$2/fb/Xvfb_screen0" "$2/first0.xwd"
    # anything but black past the header: the window is up
    [ "$(tail -c 4000000 "$2/first0.xwd" | tr -d "\\000" | head -c 1 | wc -c)" -eq 1 ] && break
  done
  for k in 1 2 3 4 5 6 7 8; do
    sleep 0.025
    cp "$2/fb/Xvfb_screen0" "$2/first$k.xwd"
  done
  sleep 1.4
  cp "$2/fb/Xvfb_screen0" "$2/shot.xwd"
  wait $sim' _ "$SIM" "$tmp" >"$tmp/xvfb.out" 2>&1
if [ ! -s "$tmp/shot.xwd" ]; then
  echo "FAIL view_xvfb: no screenshot ($(tail -n 3 "$tmp/xvfb.out" "$tmp/view.err" 2>/dev/null | tr '\n' ' '))"
  exit 0
fi

python3 - "$tmp/view.err" $sheet "$tmp/first" "$tmp/shot.xwd" <<'PY'
import re, struct, sys
err, sheet_w, sheet_h = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
def say(name, good, why):
    print(('ok %s' % name) if good else ('FAIL %s: %s' % (name, why)))

# The window the program should open: the sheet fitted into the screen less a margin.
k = min(1.0, 1240 / sheet_w, 964 / sheet_h)
win_w, win_h = int(sheet_w * k), int(sheet_h * k)

# Every frame's size, from the program's own per-frame line.
sizes = re.findall(r'^view: frame \d+: (\d+)x(\d+)', open(err).read(), re.M)
rate = re.search(r'\(([\d.]+) a second\)', open(err).read())
say('view_every_frame_full_size', sizes and all((int(w), int(h)) == (win_w, win_h) for w, h in sizes),
    'expected %dx%d, frames %s' % (win_w, win_h, sorted(set(sizes))))
say('view_keeps_redrawing', rate is not None and float(rate.group(1)) >= 1,
    'redraws a second: %s (at least 1)' % (rate.group(1) if rate else 'none reported'))
if rate:
    print('   view: %s redraws a second at real time' % rate.group(1))

def window_box(shot):
  # The box of everything not black, or None (the same reading of the XWD as look's).
  d = open(shot, 'rb').read()
  hdr = struct.unpack('>25I', d[:100])
  size, w, h, bpp, bpl, ncolors = hdr[0], hdr[4], hdr[5], hdr[11], hdr[12], hdr[19]
  pix = d[size + 12 * ncolors:]
  if bpp != 32 or len(pix) < bpl * h:
      return None
  rows = [y for y in range(0, h, 2) if any(pix[y * bpl:y * bpl + 4 * w])]
  cols = [x for x in range(0, w, 2) if any(pix[y * bpl + 4 * x:y * bpl + 4 * x + 3] for y in rows[::16])]
  return (cols[0], rows[0], cols[-1], rows[-1]) if rows and cols else None

def first_stable(prefix):
  # The first of the first frames whose window box the next capture repeats (within 2 px).
  boxes = [window_box('%s%d.xwd' % (prefix, k)) for k in range(9)]
  for k in range(8):
      a, b = boxes[k], boxes[k + 1]
      if a is not None and b is not None and max(abs(p - q) for p, q in zip(a, b)) <= 2:
          return '%s%d.xwd' % (prefix, k)
  return '%s8.xwd' % prefix

def look(shot, when):
  # XWD: a big-endian header of 25 words, the window name, the colour map, then the pixels.
  d = open(shot, 'rb').read()
  hdr = struct.unpack('>25I', d[:100])
  size, w, h, order, bpp, bpl, ncolors = hdr[0], hdr[4], hdr[5], hdr[7], hdr[11], hdr[12], hdr[19]
  pix = d[size + 12 * ncolors:]
  if bpp != 32 or len(pix) < bpl * h:
      say('view_screenshot_' + when, False, 'an XWD of %d bits a pixel, %d bytes' % (bpp, len(pix)))
      return
  def rgb(x, y):
      o = y * bpl + 4 * x
      b = pix[o:o + 4]
      return (b[2], b[1], b[0]) if order == 0 else (b[1], b[2], b[3])

  # The window: the box of everything not black (the root is black, the window never is).
  rows = [y for y in range(h) if any(pix[y * bpl:y * bpl + 4 * w])]
  x0 = x1 = None
  for y in rows[::8]:
      line = pix[y * bpl:y * bpl + 4 * w]
      xs = [x for x in range(0, w) if line[4 * x:4 * x + 3] != b'\0\0\0']
      if xs:
          x0 = xs[0] if x0 is None else min(x0, xs[0])
          x1 = xs[-1] if x1 is None else max(x1, xs[-1])
  if not rows or x0 is None:
      say('view_window_shown_' + when, False, 'the screen is black')
      return
  wy0, wy1 = rows[0], rows[-1]
  got_w, got_h = x1 - x0 + 1, wy1 - wy0 + 1
  say('view_window_size_' + when, abs(got_w - win_w) <= 2 and abs(got_h - win_h) <= 2,
      'window %dx%d at (%d, %d), expected %dx%d' % (got_w, got_h, x0, wy0, win_w, win_h))

  # The carpet's box in the window, from the field's geometry (mm -> sheet px -> window px).
  s = sheet_w / 5000.0                      # the field view spans 4200 + 2 x 400 mm
  fh = int(3300 * s)                        # 2700 + 2 x 300 mm high
  kk = min(got_w / sheet_w, got_h / sheet_h)
  ox, oy = x0 + (got_w - sheet_w * kk) / 2, wy0 + (got_h - sheet_h * kk) / 2
  want = (ox + kk * (sheet_w / 2 - 2385 * s), oy + kk * (fh / 2 - 1335 * s),
          ox + kk * (sheet_w / 2 + 2385 * s), oy + kk * (fh / 2 + 1335 * s))
  def carpet(c):
      return abs(c[0] - 40) <= 6 and abs(c[1] - 125) <= 6 and abs(c[2] - 60) <= 6
  field_bottom = int(oy + kk * fh)
  cx0 = cy0 = 10 ** 9
  cx1 = cy1 = -1
  n = 0
  for y in range(wy0, min(field_bottom, wy1 + 1)):
      for x in range(x0, x1 + 1, 2):
          if carpet(rgb(x, y)):
              n += 1
              cx0, cx1, cy0, cy1 = min(cx0, x), max(cx1, x), min(cy0, y), max(cy1, y)
  got = (cx0, cy0, cx1, cy1)
  area = (want[2] - want[0]) * (want[3] - want[1]) / 2
  say('view_field_not_blank_' + when, n > 0.5 * area, 'carpet pixels %d of about %d' % (n, area))
  off = max(abs(a - b) for a, b in zip(got, want))
  say('view_whole_field_in_place_' + when, n > 0 and off <= 3,
      'carpet box %s, expected %s (off by %.1f px)' % (got, tuple(round(v) for v in want), off))

  # The camera panels: the rows under the field and its legend hold many colours.
  colours = set()
  for y in range(int(oy + kk * (fh + 46)) + 5, wy1, 3):
      for x in range(x0, x1, 3):
          colours.add(rgb(x, y))
  say('view_cameras_drawn_' + when, len(colours) > 200, '%d colours under the field' % len(colours))

look(first_stable(sys.argv[4]), "first_frame")
look(sys.argv[5], "after_2_s")
PY
exit 0
