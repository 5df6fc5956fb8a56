"""docs/gallery/: every style and the main presets drawn from the committed photos, as small JPEGs.

    ./bootstrap gallery          (or: python3 docs/make_gallery.py [--build build])

The photos are examples/coffee.png, chelsea.png and camera.png (CC0). Each picture is rendered at the
photo's own size with the default seed, then scaled to GALLERY_WIDTH pixels wide; docs/gallery/README.md
lists them with the command that made each.
"""

import argparse
import os
import subprocess
import tempfile

import cv2

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PHOTOS = ["coffee", "chelsea", "camera"]
GALLERY_WIDTH = 360
# (file suffix, flags, what it shows)
RENDERS = [
    ("pastel", ["--style", "pastel"], "pastel, the default: strokes chosen per region (--preset auto)"),
    ("pastel-smearing", ["--style", "pastel", "--preset", "all-smearing"], "pastel, Table 1's all-smearing preset"),
    ("charcoal", ["--style", "charcoal"], "charcoal"),
    ("pencil", ["--style", "pencil"], "pencil, the default (pencil-drawn)"),
    ("pencil-dark", ["--style", "pencil", "--preset", "pencil-dark"], "pencil, Sun & Huang with the photo's contrast"),
    ("pencil-classic", ["--style", "pencil-classic"], "pencil-classic (Mao et al.'s LIC filter)"),
    ("colored-pencil", ["--style", "colored-pencil"], "colored pencil, the artist-24 set"),
]


def small_jpeg(source, destination):
    image = cv2.imread(source, cv2.IMREAD_COLOR)
    height = round(image.shape[0] * GALLERY_WIDTH / image.shape[1])
    cv2.imwrite(destination, cv2.resize(image, (GALLERY_WIDTH, height), interpolation=cv2.INTER_AREA),
                [cv2.IMWRITE_JPEG_QUALITY, 85])


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    args = parser.parse_args()
    cli = os.path.join(args.build, "pastel")
    out = os.path.join(ROOT, "docs", "gallery")
    os.makedirs(out, exist_ok=True)
    lines = ["# Gallery", "", "Made by `./bootstrap gallery` (`docs/make_gallery.py`): each photo at its own size, default "
             f"seed, scaled to {GALLERY_WIDTH} pixels wide. Photos: `examples/coffee.png`, `chelsea.png`, `camera.png` "
             "(CC0).", ""]
    with tempfile.TemporaryDirectory() as folder:
        for photo in PHOTOS:
            source = os.path.join(ROOT, "examples", photo + ".png")
            small_jpeg(source, os.path.join(out, f"{photo}.jpg"))
            lines += [f"## {photo}", "", f"![{photo}]({photo}.jpg) the photo", ""]
            for suffix, flags, what in RENDERS:
                picture = os.path.join(folder, "picture.png")
                subprocess.run([cli, "render", source, "-o", picture] + flags, check=True)
                name = f"{photo}-{suffix}.jpg"
                small_jpeg(picture, os.path.join(out, name))
                print(f"wrote docs/gallery/{name}", flush=True)
                lines += [f"![{photo}, {suffix}]({name}) {what}: `pastel render {photo}.png -o out.png {' '.join(flags)}`",
                          ""]
    with open(os.path.join(out, "README.md"), "w") as file:
        file.write("\n".join(lines))


if __name__ == "__main__":
    main()
