#!/usr/bin/env python3
"""Runs the benchmark client and prints the tables: medians of several repetitions, per style and stage
and size, with the peers measured in the same run (OpenCV ximgproc GraphSegmentation for our segmentation,
OpenCV pencilSketch for the pencil styles) and the ratios."""
import json
import subprocess
import sys
from collections import defaultdict


def run(binary, repetitions, extra):
    out = subprocess.run(
        [binary, "--benchmark_format=json", f"--benchmark_repetitions={repetitions}",
         "--benchmark_report_aggregates_only=true"] + extra,
        check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def key_of(run_name):
    parts = run_name.split("/")
    if parts[0] == "BM_Style":
        return parts[1].replace("_", "-"), f"{parts[2]}x{parts[3]}"
    return parts[0], f"{parts[1]}x{parts[2]}"


def row(label, values, sizes, fmt="{:.1f}"):
    return f"| {label} | " + " | ".join(fmt.format(values[s]) if s in values else "-" for s in sizes) + " |"


def main():
    binary = sys.argv[1] if len(sys.argv) > 1 else "build/bench/pastel_bench"
    repetitions = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    data = run(binary, repetitions, sys.argv[3:])
    medians = {}
    for entry in data["benchmarks"]:
        if entry.get("aggregate_name") == "median":
            medians[key_of(entry["run_name"])] = entry
    pixels = lambda s: int(s.split("x")[0]) * int(s.split("x")[1])
    sizes = sorted({size for _, size in medians}, key=pixels)
    header = "|---|" + "---:|" * len(sizes)
    context = data["context"]
    print(f"host: {context.get('host_name', '?')}, {context.get('num_cpus', '?')} CPUs; "
          f"median of {repetitions} repetitions; times in ms (warm: kernels compiled before timing)\n")

    wall = lambda name: {s: medians[(name, s)]["real_time"] for s in sizes if (name, s) in medians}
    styles = [s for s in ("pastel", "pencil", "pencil-classic", "charcoal", "colored-pencil") if wall(s)]
    print("| whole style (wall) | " + " | ".join(sizes) + " |")
    print(header)
    for style in styles:
        print(row(style, wall(style), sizes))
    sketch = wall("BM_OpenCVPencilSketch")
    if sketch:
        print(row("OpenCV pencilSketch (σs 60, σr 0.07, shade 0.05)", sketch, sizes))
        for style in ("pencil", "pencil-classic"):
            ours = wall(style)
            print(row(f"{style} / pencilSketch", {s: ours[s] / sketch[s] for s in sizes if s in ours and s in sketch},
                      sizes, "{:.2f}x"))

    for style in styles:
        stages = defaultdict(dict)
        for size in sizes:
            entry = medians.get((style, size))
            if not entry:
                continue
            for key, value in entry.items():
                if key.endswith("_ms"):
                    stages[key[:-3]][size] = value
        print(f"\n| {style} stage | " + " | ".join(sizes) + " |")
        print(header)
        for stage in sorted(stages, key=lambda s: -max(stages[s].values())):
            print(row(stage, stages[stage], sizes))

    search = wall("BM_ColorSearch")
    if search:
        print("\n| colored-pencil search (24 pencils, 2 transparencies, k 100) | " + " | ".join(sizes) + " |")
        print(header)
        print(row("color-search stage", search, sizes))

    ours, theirs = wall("BM_Segmentation"), wall("BM_OpenCVGraphSegmentation")
    if ours and theirs:
        print("\n| segmentation (σ 0.8, k 500, min 50) | " + " | ".join(sizes) + " |")
        print(header)
        print(row("pastel (device + host union-find)", ours, sizes))
        print(row("OpenCV ximgproc GraphSegmentation", theirs, sizes))
        print(row("speed-up (OpenCV / pastel)", {s: theirs[s] / ours[s] for s in sizes if s in ours and s in theirs},
                  sizes, "{:.2f}x"))


if __name__ == "__main__":
    main()
