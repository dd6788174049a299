"""Writes the image cases of image_files_test.cpp: PNG and JPEG files of a given size (OpenCV),
and a PNG decompression bomb written chunk by chunk with zlib (a valid 8-bit grey PNG of
WIDTH x HEIGHT zeros, about a megabyte on disk for 20000 x 20000).

usage: make_images.py png|jpeg|bomb FILE WIDTH HEIGHT [CHANNELS]
"""
import struct
import sys
import zlib

import numpy as np


def chunk(tag, data):
    body = tag + data
    return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)


def bomb(path, width, height):
    z = zlib.compressobj(9)
    row = b"\x00" * (width + 1)  # filter byte 0, then zeros
    idat = []
    for _ in range(height):
        idat.append(z.compress(row))
    idat.append(z.flush())
    ihdr = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", b"".join(idat)) +
                chunk(b"IEND", b""))


def main():
    kind, path, width, height = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
    channels = int(sys.argv[5]) if len(sys.argv) > 5 else 3
    if kind == "bomb":
        bomb(path, width, height)
        return
    import cv2
    rng = np.random.default_rng(width * 7 + height)
    shape = (height, width) if channels == 1 else (height, width, channels)
    img = rng.integers(0, 40, size=shape, dtype=np.uint8)
    if not cv2.imwrite(path, img):
        sys.exit("cannot write " + path)


if __name__ == "__main__":
    main()
