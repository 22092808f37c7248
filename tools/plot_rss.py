#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""RSS over frames as a PNG without third-party modules (tools/soak.sh): a line of the sampled RSS,
a dot and label at every 1000th frame, axes from 0. Usage: plot_rss.py rss.csv rss.png"""
import csv
import struct
import sys
import zlib

W, H, L, B, T, R = 900, 420, 70, 40, 20, 20
FONT = {  # 3x5 digits and a few letters
    "0": "111101101101111", "1": "010110010010111", "2": "111001111100111", "3": "111001111001111",
    "4": "101101111001001", "5": "111100111001111", "6": "111100111101111", "7": "111001001001001",
    "8": "111101111101111", "9": "111101111001111", "M": "101111111101101", "B": "110101110101110",
    "f": "011100110100100", "r": "000110100100100", "a": "000011101101011", "m": "000110111101101",
    "e": "010101111100011", "s": "011100010001110", " ": "000000000000000", "R": "110101110101101",
    "S": "011100010001110", ".": "000000000000010",
}


def main(csv_path, png_path):
    rows = [(int(r["frame"]), float(r["rss_mb"])) for r in csv.DictReader(open(csv_path))]
    if not rows:
        raise SystemExit("no samples")
    img = [[(255, 255, 255)] * W for _ in range(H)]
    max_f = max(f for f, _ in rows) or 1
    max_r = max(r for _, r in rows) * 1.15 or 1

    def px(f, r):
        return L + int((W - L - R) * f / max_f), H - B - int((H - B - T) * r / max_r)

    def dot(x, y, c, s=1):
        for dy in range(-s, s + 1):
            for dx in range(-s, s + 1):
                if 0 <= x + dx < W and 0 <= y + dy < H:
                    img[y + dy][x + dx] = c

    def text(x, y, s, c=(0, 0, 0)):
        for ch in s:
            g = FONT.get(ch, FONT[" "])
            for i, bit in enumerate(g):
                if bit == "1":
                    for sy in range(2):
                        for sx in range(2):
                            dot(x + (i % 3) * 2 + sx, y + (i // 3) * 2 + sy, c, 0)
            x += 8

    def line(a, b, c):
        n = max(abs(b[0] - a[0]), abs(b[1] - a[1]), 1)
        for i in range(n + 1):
            dot(a[0] + (b[0] - a[0]) * i // n, a[1] + (b[1] - a[1]) * i // n, c, 0)

    line(px(0, 0), px(max_f, 0), (0, 0, 0))
    line(px(0, 0), px(0, max_r), (0, 0, 0))
    for k in range(0, 6):
        r = max_r * k / 5
        x, y = px(0, r)
        line((x - 4, y), (x, y), (0, 0, 0))
        text(5, y - 5, "%d" % r)
    text(5, 4, "RSS MB")
    text(W - 110, H - 14, "frame")
    for a, b in zip(rows, rows[1:]):
        line(px(*a), px(*b), (40, 90, 200))
    marks = {}
    for f, r in rows:
        k = f // 1000
        if k not in marks:
            marks[k] = (f, r)
    for k, (f, r) in sorted(marks.items()):
        x, y = px(f, r)
        dot(x, y, (200, 30, 30), 3)
        text(x - 12, y - 16, "%d" % r)
        text(x - 8, H - B + 6, "%d" % (k * 1000))
    raw = b"".join(b"\x00" + bytes(v for p in row for v in p) for row in img)

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    with open(png_path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", W, H, 8, 2, 0, 0, 0)) +
                chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))
    for k, (f, r) in sorted(marks.items()):
        print("frame %6d: %.0f MB" % (f, r))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
