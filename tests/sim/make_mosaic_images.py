"""Renders test pictures for the Bayer-read-as-mono check with OpenCV and numpy, independently of
the C++ code: a colour scene (LED-like discs of several hues on a dark, noisy background, and a
colourful textured board), its raw Bayer mosaic (every pixel keeps the one channel its colour
filter passes), the same scene converted to grey by OpenCV, and a dark frame of noise only.

usage: make_mosaic_images.py OUT_DIR SEED
writes OUT_DIR/{mosaic_rggb,mosaic_bggr,grey,small_mosaic,small_grey,board_mosaic,board_grey,
dark}.png (small_*: LEDs of 1.5 to 3 px radius, as a marker seen from afar)
"""
import os
import sys

import cv2
import numpy as np


def led_scene(rng, w=640, h=480, radius_px=(5, 14)):
    img = np.zeros((h, w, 3), np.float32)
    hues = [0, 30, 60, 90, 120, 150]  # OpenCV hue, 0..180
    for i in range(14):
        cx, cy = rng.uniform(40, w - 40), rng.uniform(40, h - 40)
        r = rng.uniform(*radius_px)
        hsv = np.uint8([[[hues[i % len(hues)], 255, 255]]])
        bgr = cv2.cvtColor(hsv, cv2.COLOR_HSV2BGR)[0, 0].astype(np.float32)
        disc = np.zeros((h, w), np.float32)
        cv2.circle(disc, (int(cx), int(cy)), int(r), 1.0, -1, lineType=cv2.LINE_AA)
        disc = cv2.GaussianBlur(disc, (0, 0), max(0.8, r / 3))
        img += disc[..., None] * bgr[None, None, :] * 1.4
    img += rng.normal(6, 2, img.shape)
    return np.clip(img, 0, 255).astype(np.uint8)


def board_scene(rng, w=480, h=360):
    img = np.zeros((h, w, 3), np.uint8)
    for y in range(0, h, 24):
        for x in range(0, w, 24):
            img[y:y + 24, x:x + 24] = rng.integers(40, 256, 3)
    img = cv2.GaussianBlur(img, (0, 0), 1.2)
    return np.clip(img.astype(np.float32) + rng.normal(0, 2, img.shape), 0, 255).astype(np.uint8)


def mosaic(bgr, pattern):
    # pattern names the top-left 2x2 cell, row by row: "rggb" = R G / G B.
    b, g, r = bgr[..., 0], bgr[..., 1], bgr[..., 2]
    chan = {"r": r, "g": g, "b": b}
    out = np.zeros(bgr.shape[:2], np.uint8)
    for k, (dy, dx) in enumerate([(0, 0), (0, 1), (1, 0), (1, 1)]):
        out[dy::2, dx::2] = chan[pattern[k]][dy::2, dx::2]
    return out


def main():
    out, seed = sys.argv[1], int(sys.argv[2])
    os.makedirs(out, exist_ok=True)
    rng = np.random.default_rng(seed)
    leds = led_scene(rng)
    board = board_scene(rng)
    small = led_scene(rng, 1024, 768, (1.5, 3.0))
    cv2.imwrite(os.path.join(out, "mosaic_rggb.png"), mosaic(leds, "rggb"))
    cv2.imwrite(os.path.join(out, "mosaic_bggr.png"), mosaic(leds, "bggr"))
    cv2.imwrite(os.path.join(out, "grey.png"), cv2.cvtColor(leds, cv2.COLOR_BGR2GRAY))
    cv2.imwrite(os.path.join(out, "small_mosaic.png"), mosaic(small, "gbrg"))
    cv2.imwrite(os.path.join(out, "small_grey.png"), cv2.cvtColor(small, cv2.COLOR_BGR2GRAY))
    cv2.imwrite(os.path.join(out, "board_mosaic.png"), mosaic(board, "grbg"))
    cv2.imwrite(os.path.join(out, "board_grey.png"), cv2.cvtColor(board, cv2.COLOR_BGR2GRAY))
    dark = np.clip(rng.normal(6, 2, (480, 640)), 0, 255).astype(np.uint8)
    cv2.imwrite(os.path.join(out, "dark.png"), dark)


if __name__ == "__main__":
    main()
