#!/usr/bin/python3
"""How well a stylized picture keeps its photo at the scale a viewer reads the subject.

Run with Debian's python3 (python3-opencv, python3-skimage):  bench/fidelity.py PHOTO OUT [OUT...]

  ssim2  SSIM of the luminances after a Gaussian of sigma 2 px (1: the same structure)
  edge   share of the photo's strong edges (Canny 40/100 on sigma-2 luminance) with an output edge within 2 px
  de     mean CIEDE2000 of the two after a Gaussian of sigma 4 px; de95 its 95th percentile
  hue60  share of the photo's chromatic pixels (sigma 4: saturation > 0.25, value > 0.15) whose output hue is
         more than 60 degrees away, where the output is still chromatic (saturation > 0.125)
  tex    mean |x - Gaussian_1.5(x)| of the output's luminance over the photo's (a copy is 1.0)
"""
import sys

import cv2
import numpy as np
from skimage.color import deltaE_ciede2000, rgb2lab
from skimage.metrics import structural_similarity

NAMES = ["ssim2", "edge", "de", "de95", "hue60", "tex"]


def luminance(bgr):
    return cv2.cvtColor(bgr, cv2.COLOR_BGR2GRAY).astype(np.float64) / 255.0


def blurred(image, sigma):
    return cv2.GaussianBlur(image, (0, 0), sigma)


def strong_edges(lum):
    return cv2.Canny(blurred((lum * 255).astype(np.uint8), 2), 40, 100) > 0


def fidelity(photo, out):
    """The six figures of `out` (BGR, resized to the photo when it differs) against `photo` (BGR)."""
    if out.shape[:2] != photo.shape[:2]:
        out = cv2.resize(out, (photo.shape[1], photo.shape[0]), interpolation=cv2.INTER_AREA)
    lum_photo, lum_out = luminance(photo), luminance(out)
    ssim2 = structural_similarity(blurred(lum_photo, 2), blurred(lum_out, 2), data_range=1.0)
    photo_edges = strong_edges(lum_photo)
    out_edges_near = cv2.dilate(strong_edges(lum_out).astype(np.uint8), np.ones((5, 5), np.uint8)) > 0
    edge = (photo_edges & out_edges_near).sum() / max(photo_edges.sum(), 1)
    lab = [rgb2lab(blurred(image[..., ::-1].astype(np.float64) / 255, 4)) for image in (photo, out)]
    delta = deltaE_ciede2000(lab[0], lab[1])
    hsv = [cv2.cvtColor(blurred(image.astype(np.float32) / 255, 4), cv2.COLOR_BGR2HSV) for image in (photo, out)]
    chromatic = (hsv[0][..., 1] > 0.25) & (hsv[0][..., 2] > 0.15) & (hsv[1][..., 1] > 0.125)
    hue_gap = np.abs(hsv[0][..., 0] - hsv[1][..., 0])
    hue_gap = np.minimum(hue_gap, 360 - hue_gap)
    hue60 = (hue_gap[chromatic] > 60).mean() if chromatic.any() else 0.0
    fine = [np.abs(lum - blurred(lum, 1.5)).mean() for lum in (lum_photo, lum_out)]
    tex = fine[1] / max(fine[0], 1e-6)
    return dict(zip(NAMES, [ssim2, edge, delta.mean(), np.percentile(delta, 95), hue60, tex]))


if __name__ == "__main__":
    photo = cv2.imread(sys.argv[1], cv2.IMREAD_COLOR)
    for path in sys.argv[2:]:
        figures = fidelity(photo, cv2.imread(path, cv2.IMREAD_COLOR))
        print(path + "\t" + "\t".join(f"{name}={figures[name]:.3f}" for name in NAMES))
