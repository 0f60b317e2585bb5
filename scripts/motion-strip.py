#!/usr/bin/env python3
# scripts/motion-strip.py VIDEO.y4m OUT.png T1,T2,...: the strips of docs/motion.md.
# Crops of the head from a Y4M (luma), side by side, with fixed guide lines; second row: the
# difference from the first crop, x4. Pure Python (no PIL here).
import sys, zlib, struct
path, out, times = sys.argv[1], sys.argv[2], [float(t) for t in sys.argv[3].split(',')]
data = open(path, 'rb').read()
hdr_end = data.index(b'\n'); hdr = data[:hdr_end].split()
W = int([h for h in hdr if h.startswith(b'W')][0][1:]); H = int([h for h in hdr if h.startswith(b'H')][0][1:])
fps = [h for h in hdr if h.startswith(b'F')][0][1:].split(b':'); fps = int(fps[0]) / int(fps[1])
fsize = W * H * 3 // 2
frames = []
pos = hdr_end + 1
while pos < len(data):
    assert data[pos:pos + 5] == b'FRAME'
    pos = data.index(b'\n', pos) + 1
    frames.append(data[pos:pos + W * H]); pos += fsize
x0, y0, x1, y1 = 316, 50, 596, 470
guides_x = [456]; guides_y = [116, 428]  # nose line; forehead and chin at rest
cw, ch = x1 - x0, y1 - y0
gap = 6
rows = []
crops = []
for t in times:
    f = frames[min(len(frames) - 1, int(round(t * fps)))]
    crops.append([[f[(y0 + y) * W + x0 + x] for x in range(cw)] for y in range(ch)])
out_w = len(times) * cw + (len(times) - 1) * gap
img = [[40] * out_w for _ in range(2 * ch + gap)]
for i, c in enumerate(crops):
    ox = i * (cw + gap)
    for y in range(ch):
        for x in range(cw):
            v = c[y][x]
            if x0 + x in guides_x or y0 + y in guides_y: v = 255
            img[y][ox + x] = v
            d = min(255, 4 * abs(c[y][x] - crops[0][y][x]))
            img[ch + gap + y][ox + x] = d
raw = b''.join(b'\x00' + bytes(r) for r in img)
def chunk(t, b): return struct.pack('>I', len(b)) + t + b + struct.pack('>I', zlib.crc32(t + b) & 0xffffffff)
png = b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', out_w, len(img), 8, 0, 0, 0, 0)) + chunk(b'IDAT', zlib.compress(raw, 9)) + chunk(b'IEND', b'')
open(out, 'wb').write(png)
print(out, out_w, len(img), len(frames), 'frames')
