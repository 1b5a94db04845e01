#!/usr/bin/env python3
"""svgtext.py - reads the text of an SVG figure gnuplot wrote and checks it.

usage: svgtext.py FILE.svg [TEXT...]

Prints one line per text element (its box in SVG units and the text) and
fails (exit 1, with the reasons on stderr) when a TEXT given is missing,
when two text boxes overlap, or when a box reaches outside the canvas.

Text widths come from the advance widths in DejaVuSans.ttf when the font
is installed (read here with a small reader of the TrueType tables), else
from an average of 0.6 em a character.  A box runs from 0.76 em above the
baseline to 0.24 em below it, the ink of DejaVu Sans with descenders.
"""
import html
import math
import re
import struct
import sys

FONT = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"


def font_widths(path):
    """Advance widths in em for the code points 32..126, or None."""
    try:
        d = open(path, "rb").read()
    except OSError:
        return None
    n = struct.unpack(">H", d[4:6])[0]
    t = {}
    for i in range(n):
        tag, _, off, ln = struct.unpack(">4sIII", d[12 + 16 * i:28 + 16 * i])
        t[tag.decode("latin-1")] = off
    upem = struct.unpack(">H", d[t["head"] + 18:t["head"] + 20])[0]
    nh = struct.unpack(">H", d[t["hhea"] + 34:t["hhea"] + 36])[0]
    adv = [struct.unpack(">H", d[t["hmtx"] + 4 * i:t["hmtx"] + 4 * i + 2])[0]
           for i in range(nh)]
    co = t["cmap"]
    sub = None
    for i in range(struct.unpack(">H", d[co + 2:co + 4])[0]):
        pid, eid, off = struct.unpack(">HHI", d[co + 4 + 8 * i:co + 12 + 8 * i])
        if pid == 3 and eid == 1:
            sub = co + off
    if sub is None:
        return None
    sc = struct.unpack(">H", d[sub + 6:sub + 8])[0] // 2
    ends = struct.unpack(">%dH" % sc, d[sub + 14:sub + 14 + 2 * sc])
    p = sub + 16 + 2 * sc
    starts = struct.unpack(">%dH" % sc, d[p:p + 2 * sc])
    deltas = struct.unpack(">%dh" % sc, d[p + 2 * sc:p + 4 * sc])
    ro = p + 4 * sc
    ranges = struct.unpack(">%dH" % sc, d[ro:ro + 2 * sc])

    def glyph(c):
        for i in range(sc):
            if starts[i] <= c <= ends[i]:
                if ranges[i] == 0:
                    return (c + deltas[i]) & 0xFFFF
                a = ro + 2 * i + ranges[i] + 2 * (c - starts[i])
                g = struct.unpack(">H", d[a:a + 2])[0]
                return (g + deltas[i]) & 0xFFFF if g else 0
        return 0

    return {chr(c): adv[min(glyph(c), nh - 1)] / upem for c in range(32, 127)}


WIDTHS = font_widths(FONT)


def width(s, size):
    if WIDTHS is None:
        return 0.6 * size * len(s)
    return size * sum(WIDTHS.get(ch, 0.7) for ch in s)


GROUP = re.compile(r'<g transform="translate\(([-\d.]+),([-\d.]+)\)'
                   r'(?: rotate\(([-\d.]+)\))?"([^>]*)>\s*<text[^>]*>(.*?)</text>',
                   re.S)


def boxes(svg):
    out = []
    for m in GROUP.finditer(svg):
        x, y = float(m.group(1)), float(m.group(2))
        angle = float(m.group(3) or 0)
        attrs = m.group(4)
        text = html.unescape(re.sub(r"<[^>]*>", "", m.group(5))).strip()
        if not text:
            continue
        fs = re.search(r'font-size="([\d.]+)"', attrs)
        size = float(fs.group(1)) if fs else 12.0
        anchor = re.search(r'text-anchor="(\w+)"', attrs)
        anchor = anchor.group(1) if anchor else "start"
        w = width(text, size)
        x0 = {"start": 0, "middle": -w / 2, "end": -w}[anchor]
        corners = [(x0, -0.76 * size), (x0 + w, -0.76 * size),
                   (x0, 0.24 * size), (x0 + w, 0.24 * size)]
        a = math.radians(angle)
        pts = [(x + cx * math.cos(a) - cy * math.sin(a),
                y + cx * math.sin(a) + cy * math.cos(a)) for cx, cy in corners]
        xs = [p[0] for p in pts]
        ys = [p[1] for p in pts]
        out.append((min(xs), min(ys), max(xs), max(ys), text, size))
    return out


def main(argv):
    if len(argv) < 2:
        sys.stderr.write(__doc__)
        return 2
    svg = open(argv[1], encoding="utf-8").read()
    vb = re.search(r'viewBox="([-\d.]+) ([-\d.]+) ([-\d.]+) ([-\d.]+)"', svg)
    cw, ch = float(vb.group(3)), float(vb.group(4))
    bx = boxes(svg)
    bad = []
    for b in bx:
        print("%.1f %.1f %.1f %.1f %s" % (b[0], b[1], b[2], b[3], b[4]))
    texts = [b[4] for b in bx]
    for want in argv[2:]:
        if want not in texts:
            bad.append("missing text %r" % want)
    for b in bx:
        tol = 0.02 * b[5]
        if b[0] < -tol or b[1] < -tol or b[2] > cw + tol or b[3] > ch + tol:
            bad.append("%r reaches outside the %gx%g canvas" % (b[4], cw, ch))
    for i in range(len(bx)):
        for j in range(i + 1, len(bx)):
            p, q = bx[i], bx[j]
            tol = 0.02 * min(p[5], q[5])
            if (p[0] < q[2] - tol and q[0] < p[2] - tol and
                    p[1] < q[3] - tol and q[1] < p[3] - tol):
                bad.append("%r overlaps %r" % (p[4], q[4]))
    for b in bad:
        sys.stderr.write("svgtext: %s: %s\n" % (argv[1], b))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
