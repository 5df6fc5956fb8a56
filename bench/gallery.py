#!/usr/bin/python3
"""Contact sheets and fidelity figures: each photo beside our styles and the peers, rendered in one run.

  bench/gallery.py [--build build] [--out out/gallery] [--family pastel|pencil] PHOTO...

Per photo, out/gallery/<name>.png shows: the photo, pastel with the `building` preset (the old default),
pastel `auto` without the detail pass, the default (`auto`, detail 0.5), `auto --detail 1`, charcoal (its
default), OpenCV `stylization`, and G'MIC
`fx_painting` and `pencilbw` when Debian's `gmic` is installed. out/gallery/fidelity.md holds the figures of
bench/fidelity.py per photo and their mean (charcoal and pencilbw against the grey photo). Needs Debian's
python3-opencv and python3-skimage (run with /usr/bin/python3).

--family pencil: the photo, pencil as Sun & Huang have it (region outlines), the pencil default
(pencil-drawn), pencil-classic, colored pencil, OpenCV pencilSketch and G'MIC pencilbw, in
out/gallery/<name>-pencil.png and fidelity-pencil.md (the grey styles against the grey photo)."""
import argparse
import os
import shutil
import subprocess
import sys

import cv2
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fidelity import fidelity  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# Per family: (label, render arguments, compared with the grey photo) for ours, and G'MIC's (label, command, grey).
FAMILIES = {
    "pastel": ([("building", ["--preset", "building"], False),
                ("auto --detail 0", ["--detail", "0"], False),
                ("auto (default)", [], False),
                ("auto --detail 1", ["--detail", "1"], False),
                ("charcoal", ["--style", "charcoal"], True)],
               [("G'MIC fx_painting", ["fx_painting", "4,1.5,1.5"], False),
                ("G'MIC pencilbw", ["pencilbw", "0.3,60"], True)]),
    "pencil": ([("pencil (Sun & Huang)", ["--style", "pencil", "--preset", "pencil", "--outline-source", "regions"], True),
                ("pencil (default)", ["--style", "pencil"], True),
                ("pencil-classic", ["--style", "pencil-classic"], True),
                ("colored-pencil", ["--style", "colored-pencil"], False)],
               [("G'MIC pencilbw", ["pencilbw", "0.3,60"], True)]),
}
OURS, GMIC = FAMILIES["pastel"]
COLUMNS = ["ssim2", "edge", "tex", "de", "hue60"]


def supported(cli, label, arguments, photo, folder):
    """Whether this build renders `arguments`, tried on a small copy of the photo; says why not."""
    small = os.path.join(folder, "probe-photo.png")
    image = cv2.imread(photo, cv2.IMREAD_COLOR)
    cv2.imwrite(small, cv2.resize(image, (96, max(1, 96 * image.shape[0] // image.shape[1])),
                                  interpolation=cv2.INTER_AREA))
    run = subprocess.run([cli, "render", small, "-o", os.path.join(folder, "probe.png")] + arguments,
                         capture_output=True, text=True)
    if run.returncode != 0:
        print(f"left out {label}: {run.stderr.strip()}", file=sys.stderr)
    return run.returncode == 0


def render_all(cli, photo, folder):
    """[(label, picture, grey)] for one photo."""
    stem = os.path.splitext(os.path.basename(photo))[0]
    results = []
    for label, arguments, grey in OURS:
        out = os.path.join(folder, f"{stem}-{'-'.join(arguments).replace('--', '') or 'default'}.png")
        run = subprocess.run([cli, "render", photo, "-o", out] + arguments, capture_output=True, text=True)
        if run.returncode == 0:
            results.append((label, cv2.imread(out), grey))
        else:
            print(f"{stem}: {label}: {run.stderr.strip()}", file=sys.stderr)
    image = cv2.imread(photo, cv2.IMREAD_COLOR)
    if OURS is FAMILIES["pencil"][0]:
        sketch, _ = cv2.pencilSketch(image, sigma_s=60, sigma_r=0.07, shade_factor=0.05)
        results.append(("OpenCV pencilSketch", cv2.cvtColor(sketch, cv2.COLOR_GRAY2BGR), True))
    else:
        results.append(("OpenCV stylization", cv2.stylization(image, sigma_s=60, sigma_r=0.45), False))
    if shutil.which("gmic"):
        for label, command, grey in GMIC:
            out = os.path.join(folder, f"{stem}-gmic-{command[0]}.png")
            subprocess.run(["gmic", "-v", "-", photo] + command + ["o", out], check=True, capture_output=True)
            results.append((label, cv2.imread(out), grey))
    return image, results


def contact_sheet(photo, results, path):
    tiles = [("photo", photo)] + [(label, picture) for label, picture, _ in results]
    height, width = photo.shape[:2]
    columns = 4
    framed = []
    for label, picture in tiles:
        tile = np.full((height + 36, width, 3), 255, np.uint8)
        tile[36:, :] = cv2.resize(picture, (width, height)) if picture.shape[:2] != (height, width) else picture
        cv2.putText(tile, label, (6, 26), cv2.FONT_HERSHEY_SIMPLEX, 0.8, (0, 0, 0), 2, cv2.LINE_AA)
        framed.append(tile)
    while len(framed) % columns:
        framed.append(np.full_like(framed[0], 255))
    rows = [np.hstack(framed[i:i + columns]) for i in range(0, len(framed), columns)]
    cv2.imwrite(path, np.vstack(rows))


def markdown(per_photo):
    labels = [label for label, _ in next(iter(per_photo.values()))]
    lines = ["| photo | " + " | ".join(labels) + " |", "|---|" + "---:|" * len(labels)]
    means = {label: {c: [] for c in COLUMNS} for label in labels}
    for name, rows in per_photo.items():
        cells = []
        for label, figures in rows:
            for c in COLUMNS:
                means[label][c].append(figures[c])
            cells.append(" / ".join(f"{figures[c]:.2f}" if c != "de" else f"{figures[c]:.1f}" for c in COLUMNS))
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    lines.append("| **mean** | " + " | ".join(
        " / ".join(f"**{np.mean(means[label][c]):.2f}**" if c != "de" else f"**{np.mean(means[label][c]):.1f}**"
                   for c in COLUMNS) for label in labels) + " |")
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    parser.add_argument("--out", default=os.path.join(ROOT, "out", "gallery"))
    parser.add_argument("--family", choices=sorted(FAMILIES), default="pastel")
    parser.add_argument("photos", nargs="+")
    args = parser.parse_args()
    cli = os.path.join(args.build, "pastel")
    os.makedirs(args.out, exist_ok=True)
    global OURS, GMIC
    OURS, GMIC = FAMILIES[args.family]
    OURS[:] = [entry for entry in OURS if supported(cli, entry[0], entry[1], args.photos[0], args.out)]
    per_photo = {}
    for photo in args.photos:
        image, results = render_all(cli, photo, args.out)
        name = os.path.splitext(os.path.basename(photo))[0]
        if name in per_photo:  # two photos of one name: the second is told by its folder
            name = f"{name} ({os.path.basename(os.path.dirname(os.path.abspath(photo)))})"
        suffix = "" if args.family == "pastel" else f"-{args.family}"
        contact_sheet(image, results, os.path.join(args.out, f"{name}{suffix}.png"))
        grey = cv2.cvtColor(cv2.cvtColor(image, cv2.COLOR_BGR2GRAY), cv2.COLOR_GRAY2BGR)
        per_photo[name] = [(label, fidelity(grey if is_grey else image, picture)) for label, picture, is_grey in results]
    table = markdown(per_photo)
    with open(os.path.join(args.out, f"fidelity-{args.family}.md"), "w") as file:
        file.write(table + "\n")
    print(table)


if __name__ == "__main__":
    main()
