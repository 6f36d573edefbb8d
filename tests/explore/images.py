"""Picture helpers of the explorer's tests: the golden-image comparison and X11 window dumps."""
import struct

from PIL import Image

# tests/golden/README.md's thresholds: channel tolerance, share of differing pixels, mean difference.
GOLDEN = (40, 0.0005, 0.5)


def compare(a, b):
    """(differing fraction, mean abs difference) of two RGB images of one size, tolerance GOLDEN[0]."""
    pa, pb = a.convert("RGB").tobytes(), b.convert("RGB").tobytes()
    differing, total = 0, 0
    for i in range(0, len(pa), 3):
        d = max(abs(pa[i] - pb[i]), abs(pa[i + 1] - pb[i + 1]), abs(pa[i + 2] - pb[i + 2]))
        total += abs(pa[i] - pb[i]) + abs(pa[i + 1] - pb[i + 1]) + abs(pa[i + 2] - pb[i + 2])
        if d > GOLDEN[0]:
            differing += 1
    pixels = len(pa) // 3
    return differing / pixels, total / (pixels * 3)


def read_xwd(path):
    """An `xwd` dump of a true-colour screen (ZPixmap, 24 or 32 bits per pixel) as an RGB image."""
    with open(path, "rb") as f:
        data = f.read()
    fields = struct.unpack(">25I", data[:100])
    header_size, pixmap_format, width, height = fields[0], fields[2], fields[4], fields[5]
    byte_order, bits_per_pixel, bytes_per_line, ncolors = fields[7], fields[11], fields[12], fields[19]
    if pixmap_format != 2 or bits_per_pixel not in (24, 32):
        raise ValueError(f"{path}: xwd format {pixmap_format} with {bits_per_pixel} bits per pixel "
                         "(expected ZPixmap, 24 or 32)")
    offset = header_size + ncolors * 12
    raw = data[offset:offset + bytes_per_line * height]
    mode = ("BGRX" if byte_order == 0 else "XRGB") if bits_per_pixel == 32 else ("BGR" if byte_order == 0 else "RGB")
    return Image.frombuffer("RGB", (width, height), raw, "raw", mode, bytes_per_line, 1)
