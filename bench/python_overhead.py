"""The Python package against the public C++ interface on the same photo, same run.

    build-python/venv/bin/python bench/python_overhead.py PHOTO.ppm build/bench/pastel_api_render [STYLE...]

Each round runs the C++ client (a process: one render to compile, then REPEATS timed) and then REPEATS timed
renders of the same array through one pastel.Renderer; the medians over ROUNDS rounds are printed as
`STYLE cpp_ms python_ms ratio`.
"""

import statistics
import subprocess
import sys
import time

import numpy as np

import pastel

ROUNDS, REPEATS = 5, 3


def read_ppm(path):
    with open(path, "rb") as file:
        data = file.read()
    magic, width, height, maximum = data.split(maxsplit=4)[:4]
    assert magic == b"P6" and maximum == b"255", "an 8-bit binary PPM"
    width, height = int(width), int(height)
    return np.frombuffer(data[len(data) - width * height * 3:], np.uint8).reshape(height, width, 3)


def main():
    photo, client, styles = read_ppm(sys.argv[1]), sys.argv[2], sys.argv[3:] or ["pastel", "pencil"]
    renderer = pastel.Renderer()
    for style in styles:
        renderer.render(photo, style=style)
        ours, theirs = [], []
        for _ in range(ROUNDS):
            run = subprocess.run([client, sys.argv[1], style, str(REPEATS)], check=True, capture_output=True, text=True)
            theirs += [float(line) for line in run.stdout.split()]
            for _ in range(REPEATS):
                start = time.perf_counter()
                renderer.render(photo, style=style)
                ours.append((time.perf_counter() - start) * 1000)
        cpp, python = statistics.median(theirs), statistics.median(ours)
        print(f"{style} {cpp:.1f} {python:.1f} {python / cpp:.3f}", flush=True)


if __name__ == "__main__":
    main()
