#!/usr/bin/env python3
"""Pixel statistics of PNG screenshots, with the Python standard library only (zlib, struct).

  png_stats.py stats FILE [--left X]   one JSON line: width, height, background (the most common
                                       colour), fractions of non-background and of red pixels
  png_stats.py diff A B [--left X]     one JSON line: fraction of pixels that differ

--left X ignores the columns left of X (the viewer's panel), so that only the 3-D view counts.
"""
import collections
import json
import struct
import sys
import zlib


def read_png(path):
    """(width, height, rows) with rows a list of bytes objects, 3 bytes (RGB) per pixel."""
    with open(path, 'rb') as f:
        data = f.read()
    if data[:8] != b'\x89PNG\r\n\x1a\n':
        raise SystemExit(f'{path}: not a PNG file')
    pos, idat, header = 8, [], None
    while pos < len(data):
        length, kind = struct.unpack('>I4s', data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        pos += 12 + length
        if kind == b'IHDR':
            header = struct.unpack('>IIBBBBB', body)
        elif kind == b'IDAT':
            idat.append(body)
        elif kind == b'IEND':
            break
    width, height, depth, color, _, _, interlace = header
    channels = {2: 3, 6: 4}.get(color)
    if depth != 8 or channels is None or interlace != 0:
        raise SystemExit(f'{path}: only 8-bit RGB/RGBA non-interlaced PNGs are supported')
    raw = zlib.decompress(b''.join(idat))
    stride = width * channels
    rows, previous = [], bytearray(stride)
    for y in range(height):
        start = y * (stride + 1)
        kind = raw[start]
        line = bytearray(raw[start + 1:start + 1 + stride])
        if kind == 1:
            for i in range(channels, stride):
                line[i] = (line[i] + line[i - channels]) & 0xFF
        elif kind == 2:
            for i in range(stride):
                line[i] = (line[i] + previous[i]) & 0xFF
        elif kind == 3:
            for i in range(stride):
                left = line[i - channels] if i >= channels else 0
                line[i] = (line[i] + ((left + previous[i]) >> 1)) & 0xFF
        elif kind == 4:
            for i in range(stride):
                a = line[i - channels] if i >= channels else 0
                b = previous[i]
                c = previous[i - channels] if i >= channels else 0
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + pred) & 0xFF
        previous = line
        if channels == 4:
            rgb = bytearray(width * 3)
            rgb[0::3], rgb[1::3], rgb[2::3] = line[0::4], line[1::4], line[2::4]
            line = rgb
        rows.append(bytes(line))
    return width, height, rows


def pixels(rows, left):
    for row in rows:
        for i in range(3 * left, len(row), 3):
            yield row[i], row[i + 1], row[i + 2]


def stats(path, left):
    width, height, rows = read_png(path)
    counts = collections.Counter(pixels(rows, left))
    total = sum(counts.values())
    background, bg_count = counts.most_common(1)[0]
    red = sum(n for (r, g, b), n in counts.items() if r > 150 and g < 100 and b < 100)
    return {'width': width, 'height': height, 'background': list(background),
            'non_background': round(1 - bg_count / total, 6), 'red': round(red / total, 6)}


def diff(a, b, left):
    wa, ha, ra = read_png(a)
    wb, hb, rb = read_png(b)
    if (wa, ha) != (wb, hb):
        return {'differ': 1.0, 'note': 'sizes differ'}
    different = sum(1 for p, q in zip(pixels(ra, left), pixels(rb, left)) if p != q)
    return {'differ': round(different / ((wa - left) * ha), 6)}


def main(argv):
    left = 0
    if '--left' in argv:
        i = argv.index('--left')
        left = int(argv[i + 1])
        argv = argv[:i] + argv[i + 2:]
    if len(argv) == 2 and argv[0] == 'stats':
        print(json.dumps(stats(argv[1], left)))
    elif len(argv) == 3 and argv[0] == 'diff':
        print(json.dumps(diff(argv[1], argv[2], left)))
    else:
        raise SystemExit(__doc__)


if __name__ == '__main__':
    main(sys.argv[1:])
