#!/usr/bin/env python3
"""Runs the benchmark client and prints a table: medians of several repetitions, per stage and size, with
our segmentation against OpenCV ximgproc's GraphSegmentation measured in the same run."""
import json
import subprocess
import sys
from collections import defaultdict


def run(binary, repetitions):
    out = subprocess.run(
        [binary, "--benchmark_format=json", f"--benchmark_repetitions={repetitions}",
         "--benchmark_report_aggregates_only=true"],
        check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def main():
    binary = sys.argv[1] if len(sys.argv) > 1 else "build/bench/pastel_bench"
    repetitions = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    data = run(binary, repetitions)
    medians = {}
    for entry in data["benchmarks"]:
        if entry.get("aggregate_name") != "median":
            continue
        name, width, height = entry["run_name"].split("/")[:3]
        medians[(name, f"{width}x{height}")] = entry
    sizes = sorted({size for _, size in medians}, key=lambda s: int(s.split("x")[0]) * int(s.split("x")[1]))
    context = data["context"]
    print(f"host: {context.get('host_name', '?')}, {context.get('num_cpus', '?')} CPUs; "
          f"median of {repetitions} repetitions; times in ms\n")

    stages = defaultdict(dict)
    for (name, size), entry in medians.items():
        if name != "BM_PastelStyle":
            continue
        for key, value in entry.items():
            if key.endswith("_ms"):
                stages[key[:-3]][size] = value
        stages["(whole style, wall)"][size] = entry["real_time"]
    print("| pastel stage (building preset) | " + " | ".join(sizes) + " |")
    print("|---|" + "---:|" * len(sizes))
    order = sorted(stages, key=lambda s: (s.startswith("("), -max(stages[s].values())))
    for stage in order:
        print(f"| {stage} | " + " | ".join(f"{stages[stage].get(s, float('nan')):.1f}" for s in sizes) + " |")

    print("\n| segmentation (σ 0.8, k 500, min 50) | " + " | ".join(sizes) + " |")
    print("|---|" + "---:|" * len(sizes))
    ours = {s: medians[("BM_Segmentation", s)]["real_time"] for s in sizes if ("BM_Segmentation", s) in medians}
    theirs = {s: medians[("BM_OpenCVGraphSegmentation", s)]["real_time"] for s in sizes
              if ("BM_OpenCVGraphSegmentation", s) in medians}
    print("| pastel (device + host union-find) | " + " | ".join(f"{ours.get(s, float('nan')):.1f}" for s in sizes) + " |")
    print("| OpenCV ximgproc GraphSegmentation | " + " | ".join(f"{theirs.get(s, float('nan')):.1f}" for s in sizes) + " |")
    print("| speed-up (OpenCV / pastel) | " + " | ".join(
        f"{theirs[s] / ours[s]:.2f}x" if s in ours and s in theirs else "-" for s in sizes) + " |")


if __name__ == "__main__":
    main()
