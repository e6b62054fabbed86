#!/usr/bin/env python3
"""Growth exponents from gibench_micro's JSON output (docs/performance.md).

Usage:
  build/bench/gibench_micro --benchmark_filter='BvhBuild|RadiositySolve' \
      --benchmark_out=micro.json --benchmark_out_format=json
  python3 bench/fit_growth.py micro.json

For every benchmark family whose runs carry an "N" counter (triangles for BvhBuild, patches
for RadiositySolve), fits log(time) = a + k·log(N) by least squares over the sizes and prints
k, the growth exponent, with the slope between the two largest sizes. With repetitions, the
median of each size is used.
"""
import json
import math
import re
import sys
from collections import defaultdict


def runs_by_family(results):
    has_median = any(b.get("aggregate_name") == "median" for b in results["benchmarks"])
    families = defaultdict(list)
    for b in results["benchmarks"]:
        if "N" not in b:
            continue
        if has_median and b.get("aggregate_name") != "median":
            continue
        if not has_median and b.get("run_type") == "aggregate":
            continue
        name = re.sub(r"/(real|manual)_time.*$", "", b["run_name"] if "run_name" in b else b["name"])
        family = re.sub(r"/\d+$", "", name)
        families[family].append((float(b["N"]), float(b["real_time"])))
    return families


def slope(points):
    xs = [math.log(n) for n, _ in points]
    ys = [math.log(t) for _, t in points]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        results = json.load(f)
    families = runs_by_family(results)
    if not families:
        sys.exit("no benchmark with an N counter in " + sys.argv[1])
    print(f"{'family':32} {'sizes':>5} {'N range':>21} {'exponent':>9} {'last pair':>9}")
    for family, points in sorted(families.items()):
        points.sort()
        if len(points) < 2:
            continue
        last = slope(points[-2:])
        print(f"{family:32} {len(points):5d} {points[0][0]:10.0f}-{points[-1][0]:<10.0f} "
              f"{slope(points):9.2f} {last:9.2f}")


if __name__ == "__main__":
    main()
