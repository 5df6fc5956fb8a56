"""Draws a photo in every style, with Pillow for the files and numpy arrays in between:

    python examples/python/draw.py PHOTO [OUTPUT_FOLDER]      (pip install pillow first)

Each style's drawing goes to OUTPUT_FOLDER/NAME-STYLE.png (default: the current folder).
"""

import os
import sys
import time

import numpy as np
from PIL import Image

import pastel


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    source, folder = sys.argv[1], sys.argv[2] if len(sys.argv) == 3 else "."
    photo = np.asarray(Image.open(source).convert("RGB"))
    renderer = pastel.Renderer()  # one device, compiled once for every style below
    print(f"pastel {pastel.__version__} on {renderer.device_name}")
    name = os.path.splitext(os.path.basename(source))[0]
    for style in pastel.styles():
        start = time.perf_counter()
        try:
            drawing = renderer.render(photo, style=style, seed=1)
        except pastel.Error as error:  # InvalidArgument for what it refuses, Error for anything else
            sys.exit(f"{source}: {error}")
        path = os.path.join(folder, f"{name}-{style}.png")
        Image.fromarray(drawing).save(path)
        print(f"{path}: {drawing.shape[1]}x{drawing.shape[0]} in {time.perf_counter() - start:.2f} s")


if __name__ == "__main__":
    main()
