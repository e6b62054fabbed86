"""Renders one matrix cell with Mitsuba 3 for gibench's peer renderer `mitsuba:path`.

gibench runs this script with the Python of the virtual environment that
`scripts/setup.sh --mitsuba` makes (harness/mitsuba_peer.h); it is not meant to be run by
hand, but it can be:

  python scripts/mitsuba_render.py --scene scene.xml --variant scalar_rgb --max-depth 65 \
      --rr-depth 5 --seeds 11,12 --spp 64 --out-dir DIR

The scene is a file written by `gibench export --format mitsuba`, which declares the
parameters spp, max_depth and rr_depth (docs/scene-format.md, "Exporting to Mitsuba 3").

What it does, in order, each step timed on its own (docs/peers.md):
  1. loads the scene (Mitsuba builds its BVH here): `load_seconds`, not part of the cost;
  2. renders one untimed sample per pixel with a seed no cell uses, so that the LLVM
     variants compile their kernels before the clock runs: `warmup_seconds`;
  3. a sample budget (--spp N): one render of N samples per pixel with the first seed;
     a time budget (--seconds B): a calibration render of --calibration-spp samples per
     pixel with the first seed, then renders with the next seeds, each of as many samples
     per pixel as fill the rest of B at the rate of the largest render so far, until less
     than 2% of B is left (a short render's rate is diluted by the per-render overhead, so
     the first prediction falls short and the next one fills the rest), at most one render
     per seed given.
Each render's time runs from the call to the finished image (dr.eval and a sync, so that
the LLVM variants' asynchronous launches are inside it). Each image goes to
DIR/render-<k>.exr, linear RGB; DIR/result.json lists the renders, their spp, seeds and
seconds, and the versions. Any failure is a message on stderr and exit status 1.
"""

import argparse
import json
import pathlib
import sys
import time


def fail(message):
    print(f"mitsuba_render.py: error: {message}", file=sys.stderr)
    sys.exit(1)


def parse_args():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scene", required=True, type=pathlib.Path)
    parser.add_argument("--variant", required=True)
    parser.add_argument("--max-depth", required=True, type=int)
    parser.add_argument("--rr-depth", required=True, type=int)
    parser.add_argument("--threads", type=int, default=0, help="0: every hardware thread")
    parser.add_argument("--seeds", required=True,
                        help="comma-separated 32-bit seeds, one per render, in order")
    budget = parser.add_mutually_exclusive_group(required=True)
    budget.add_argument("--spp", type=int)
    budget.add_argument("--seconds", type=float)
    parser.add_argument("--calibration-spp", type=int, default=4)
    parser.add_argument("--out-dir", required=True, type=pathlib.Path)
    args = parser.parse_args()
    args.seeds = [int(s) for s in args.seeds.split(",")]
    if not args.seeds or any(s < 0 or s >= 2**32 - 1 for s in args.seeds):
        fail("--seeds needs seeds in [0, 2^32 - 1)")
    if args.spp is not None and args.spp < 1:
        fail("--spp must be at least 1")
    if args.seconds is not None and args.seconds <= 0:
        fail("--seconds must be positive")
    if args.calibration_spp < 1:
        fail("--calibration-spp must be at least 1")
    return args


def main():
    args = parse_args()
    try:
        import drjit as dr
        import mitsuba as mi
    except ImportError as e:
        fail(f"cannot import Mitsuba 3 ({e}); `scripts/setup.sh --mitsuba` installs it")
    if args.variant not in mi.variants():
        fail(f"variant '{args.variant}' is not one of this Mitsuba's: {', '.join(mi.variants())}")
    try:
        mi.set_variant(args.variant)
    except Exception as e:  # an LLVM variant without libLLVM says so here
        fail(f"cannot use variant '{args.variant}': {e}")
    if args.threads > 0:
        dr.set_thread_count(args.threads)

    def render(spp, seed):
        start = time.perf_counter()
        image = mi.render(scene, spp=spp, seed=seed)
        dr.eval(image)
        dr.sync_thread()
        seconds = time.perf_counter() - start
        return image, seconds

    start = time.perf_counter()
    try:
        scene = mi.load_file(str(args.scene), max_depth=str(args.max_depth),
                             rr_depth=str(args.rr_depth), spp="1")
    except Exception as e:
        fail(f"cannot load {args.scene}: {e}")
    load_seconds = time.perf_counter() - start
    _, warmup_seconds = render(1, 2**32 - 1)

    out_dir = args.out_dir
    out_dir.mkdir(parents=True, exist_ok=True)
    renders = []
    seeds = list(args.seeds)
    spp = args.spp if args.spp is not None else args.calibration_spp
    best_rate = None  # samples per pixel per second of the largest render so far
    while spp is not None and seeds:
        seed = seeds.pop(0)
        image, seconds = render(spp, seed)
        name = f"render-{len(renders)}.exr"
        mi.util.write_bitmap(str(out_dir / name), image, write_async=False)
        renders.append({"spp": spp, "seed": seed, "seconds": seconds, "image": name})
        spp = None
        if args.seconds is None:
            break
        if best_rate is None or renders[-1]["spp"] >= max(r["spp"] for r in renders[:-1]):
            best_rate = renders[-1]["spp"] / seconds
        rest = args.seconds - sum(r["seconds"] for r in renders)
        if rest > 0.02 * args.seconds:
            spp = max(1, int(0.98 * rest * best_rate))

    result = {
        "mitsuba_version": mi.__version__,
        "drjit_version": dr.__version__,
        "variant": args.variant,
        "threads": dr.thread_count(),
        "load_seconds": load_seconds,
        "warmup_seconds": warmup_seconds,
        "renders": renders,
    }
    if args.seconds is not None:
        result["calibration_spp_per_second"] = renders[0]["spp"] / renders[0]["seconds"]
        result["final_spp_per_second"] = best_rate
    (out_dir / "result.json").write_text(json.dumps(result, indent=1) + "\n")


if __name__ == "__main__":
    main()
