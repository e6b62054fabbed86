#!/usr/bin/env python3
"""gibench's path tracer against Mitsuba 3 on one Mitsuba XML scene (run by bench-peer.sh).

Both renderers load the same file, with two changes written into a copy: a box pixel filter
(gibench's pixel estimate is the box filter's) and the integrator's max_depth set to
--max-bounces + 1 (Mitsuba counts path vertices after the camera, gibench scattering events:
max_depth 2 and max_bounces 1 are both direct light). The runs alternate, gibench first, each
with its own seed. Per renderer it reports:
  * samples/s: camera samples of the fastest run over its render time (Mitsuba: the render
    call up to the finished image, after one untimed render that compiles its kernels;
    gibench: time_seconds.render of its result);
  * per-sample variance: the mean over pixels of the luminance variance between the runs'
    images, times spp (both measured the same way, from independent renders);
  * efficiency = samples/s / per-sample variance, and the ratio gibench / Mitsuba, which is
    the ratio of times to equal error.
"""
import argparse
import json
import os
import pathlib
import platform
import re
import subprocess
import sys
import time

import drjit as dr
import mitsuba as mi
import numpy as np


def luminance(image):
    rgb = np.asarray(image, dtype=np.float64)[..., :3]
    return rgb @ np.array([0.2126, 0.7152, 0.0722])


def read_exr(path):
    return np.array(mi.Bitmap(str(path)).convert(mi.Bitmap.PixelFormat.RGB,
                                                 mi.Struct.Type.Float32, False))


def bench_copy(scene, out, max_depth):
    text = scene.read_text()
    text, filters = re.subn(r'<rfilter type="[^"]*"', '<rfilter type="box"', text)
    text, depths = re.subn(r'(<integer name="max_depth" value=")[^"]*(")',
                           rf"\g<1>{max_depth}\g<2>", text)
    if filters != 1 or depths != 1:
        sys.exit(f"{scene}: expected one rfilter and one integrator max_depth to set")
    copy = out / scene.name
    copy.write_text(text)
    return copy


def cpu_name():
    for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
        if line.startswith("model name"):
            return line.split(":", 1)[1].strip()
    return platform.processor()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--gibench", required=True)
    parser.add_argument("--scene", required=True, type=pathlib.Path)
    parser.add_argument("--variant", default="llvm_ad_rgb")
    parser.add_argument("--spp", type=int, default=64)
    parser.add_argument("--runs", type=int, default=16,
                        help="alternating runs of each (>= 2); the variance of heavy-tailed "
                        "images needs many (4 read 0.82 where 16 read 0.97, docs/performance.md)")
    parser.add_argument("--resolution", type=int, default=256)
    parser.add_argument("--max-bounces", type=int, default=5)
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("out/bench-peer"))
    args = parser.parse_args()
    if args.runs < 2:
        sys.exit("--runs must be at least 2: the variance comes from independent runs")
    args.out.mkdir(parents=True, exist_ok=True)
    scene_file = bench_copy(args.scene, args.out, args.max_bounces + 1)

    mi.set_variant(args.variant)
    params = {"spp": str(args.spp), "resx": str(args.resolution), "resy": str(args.resolution)}
    scene = mi.load_file(str(scene_file), **params)
    warm = mi.render(scene, spp=args.spp, seed=10_000)  # compiles the kernels; not timed
    dr.eval(warm)
    dr.sync_thread()

    times = {"gibench": [], "mitsuba": []}
    images = {"gibench": [], "mitsuba": []}
    loads = []
    for run in range(args.runs):
        loads.append(os.getloadavg()[0])
        exr = args.out / f"gibench-{run}.exr"
        subprocess.run([args.gibench, "render", "--scene", str(scene_file), "--algorithm", "path",
                        "--spp", str(args.spp), "--set", f"max_bounces={args.max_bounces}",
                        "--resolution", f"{args.resolution}x{args.resolution}", "--seed",
                        str(run + 1), "--no-progress", "-o", str(exr)],
                       check=True, stdout=subprocess.DEVNULL)
        result = json.loads(exr.with_suffix(".json").read_text())
        times["gibench"].append(result["time_seconds"]["render"])
        images["gibench"].append(read_exr(exr))

        start = time.perf_counter()
        image = mi.render(scene, spp=args.spp, seed=run + 1)
        dr.eval(image)
        dr.sync_thread()
        times["mitsuba"].append(time.perf_counter() - start)
        images["mitsuba"].append(np.array(image))
    loads.append(os.getloadavg()[0])

    samples = args.resolution * args.resolution * args.spp
    report = {"scene": str(args.scene), "variant": args.variant, "spp": args.spp,
              "resolution": args.resolution, "max_bounces": args.max_bounces,
              "runs": args.runs, "cpu": cpu_name(), "cores": os.cpu_count(),
              "mitsuba": mi.__version__, "load_average": [min(loads), max(loads)]}
    for name in ("gibench", "mitsuba"):
        stack = np.stack([luminance(i) for i in images[name]])
        report[name] = {
            "seconds": times[name],
            "samples_per_second": samples / min(times[name]),
            "per_sample_variance": float(np.mean(np.var(stack, axis=0, ddof=1))) * args.spp,
            "image_mean": float(np.mean(stack)),
        }
        report[name]["efficiency"] = (report[name]["samples_per_second"] /
                                      report[name]["per_sample_variance"])
    g, m = report["gibench"], report["mitsuba"]
    report["ratio"] = {
        "samples_per_second": g["samples_per_second"] / m["samples_per_second"],
        "per_sample_variance": g["per_sample_variance"] / m["per_sample_variance"],
        "efficiency": g["efficiency"] / m["efficiency"],
        "image_mean": g["image_mean"] / m["image_mean"],
    }
    (args.out / "bench-peer.json").write_text(json.dumps(report, indent=2) + "\n")

    print(f"{args.scene}, {args.resolution}x{args.resolution}, {args.spp} spp, "
          f"max_bounces {args.max_bounces}, {args.runs} alternating runs; {report['cpu']}, "
          f"{report['cores']} cores, load {loads[0]:.1f}-{max(loads):.1f}")
    print(f"{'':24} {'M samples/s':>12} {'var/sample':>11} {'image mean':>11}")
    for name, label in (("gibench", "gibench path"), ("mitsuba", f"Mitsuba {args.variant}")):
        r = report[name]
        print(f"{label:24} {r['samples_per_second'] / 1e6:12.3f} "
              f"{r['per_sample_variance']:11.5f} {r['image_mean']:11.5f}")
    ratio = report["ratio"]
    print(f"gibench / Mitsuba: rate {ratio['samples_per_second']:.3f}x, variance "
          f"{ratio['per_sample_variance']:.3f}x, image mean {ratio['image_mean']:.4f}, "
          f"efficiency (time to equal error) {ratio['efficiency']:.3f}x")
    print(f"-> {args.out / 'bench-peer.json'}")


if __name__ == "__main__":
    main()
