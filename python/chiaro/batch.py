"""python3 -m chiaro.batch: chiaro's batches as tasks on a Dask cluster.

    python3 -m chiaro.batch tonemap 'in/*.exr' OUTDIR [tonemap options] [--scheduler ADDR]
    python3 -m chiaro.batch ao-bake 'assets/*.obj' OUTDIR [--samples N ...] [--scheduler ADDR]
    python3 -m chiaro.batch render SCENE OUTDIR --frames N [--chunk K] [--scheduler ADDR]

Each file is one task that calls the chiaro module in the worker's process (no subprocess,
no start-up per file). By default the tasks run on a dask.distributed LocalCluster on this
machine (one single-threaded worker process per core); with --scheduler tcp://HOST:PORT they
run on an existing cluster (`dask scheduler` / `dask worker`, dask-jobqueue, dask-kubernetes),
whose workers must import the same chiaro and see the same files (a shared file system).

Outputs are named as the CLI's batches name them, OUTDIR/<input stem><suffix>.<format>, and
are written atomically: a task writes into OUTDIR/.chiaro-batch-<id>/ and renames the file
into OUTDIR when it is complete, so a worker killed mid-write leaves no partial output; Dask
runs that worker's tasks again elsewhere, and the folder goes at the end. A file that cannot
be read or mapped is reported in one line and the rest go on (exit code 2 if any failed);
--skip-existing resumes a batch. docs/distributed.md says more.
"""

import argparse
import glob
import os
import shutil
import sys
import time
import uuid

# The formats whose outputs are display codes; the rest are linear floats.
_INTEGER_FORMATS = ("png", "jpg", "tif")
_FLOAT_FORMATS = ("exr", "pfm", "hdr")


def output_path(inp, outdir, suffix, fmt):
    """OUTDIR/<stem of the input><suffix>.<format>, as `chiaro tonemap IN... -o DIR`."""
    name = os.path.basename(inp)
    stem = name[len("builtin:"):] if name.startswith("builtin:") else os.path.splitext(name)[0]
    return os.path.join(outdir, f"{stem}{suffix}.{fmt}")


def _publish(write, out, tmpdir):
    """Writes through `write(path)` into `tmpdir`, then renames the file to `out`."""
    tmp = os.path.join(tmpdir, f"{uuid.uuid4().hex}-{os.path.basename(out)}")
    try:
        write(tmp)
        os.replace(tmp, out)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def tonemap_file(inp, out, tmpdir, op, params, encode, write):
    """One task: `inp` tone-mapped into `out`. Returns a dict; an `error` key on failure."""
    import chiaro

    try:
        params = dict(params)
        max_pixels = int(params.pop("max_pixels", 1 << 28))
        # As the CLI: without nits_per_unit, an EXR's whiteLuminance sets the units.
        if "nits_per_unit" not in params:
            white = chiaro.read_image_info(inp).get("white_luminance_cd_m2")
            if white:
                params["nits_per_unit"] = white
        image = chiaro.read_image(inp, max_pixels)
        integer = out.rsplit(".", 1)[-1] in _INTEGER_FORMATS
        display, report = chiaro.tonemap(image, op, encode=integer, **encode, **params)
        _publish(lambda p: chiaro.write_image(p, display, **write), out, tmpdir)
        return {"input": inp, "output": out, "pixels": report["pixels"]}
    except (ValueError, OSError, RuntimeError) as e:
        return {"input": inp, "error": str(e)}


def ao_bake_file(mesh, out, tmpdir, params):
    """One task: `mesh` baked into `out` (vertex mode)."""
    import chiaro

    try:
        stats = {}

        def write(p):
            stats.update(chiaro.ao_bake_file(mesh, p, **params))

        _publish(write, out, tmpdir)
        return {"input": mesh, "output": out, "rays": stats.get("rays", 0)}
    except (ValueError, OSError, RuntimeError) as e:
        return {"input": mesh, "error": str(e)}


# A worker's renderers, by thread, scene and options: the EGL context and scene stay loaded
# between the frame ranges it is given (a context is current on the thread that made it).
_RENDERERS = {}


def render_range(scene, start, stop, frames, fps, preroll, options, outdir, tmpdir):
    """One task: frames [start, stop) of `frames` along the scene's camera path, written as
    OUTDIR/frame_NNNN.png. With the eye's adaptation on, `preroll` frames before `start`
    are rendered first (not written), so the range begins adapted as a single process
    would be after them."""
    import chiaro

    try:
        import threading

        key = (threading.get_ident(), scene, tuple(sorted(options.items())))
        r = _RENDERERS.get(key)
        if r is None:
            r = _RENDERERS[key] = chiaro.Renderer(scene, **options)
        t = lambda f: 0.0 if frames == 1 else f / (frames - 1)  # noqa: E731
        first = max(0, start - preroll) if options.get("adaptation", True) else start
        written = []
        for f in range(first, stop):
            codes = r.render(t(f), dt=1.0 / fps, cut=f == first)
            if f >= start:
                out = os.path.join(outdir, f"frame_{f:04d}.png")
                _publish(lambda p: chiaro.write_image(p, codes), out, tmpdir)
                written.append(out)
        return {"input": f"{scene} frames {start}-{stop - 1}", "output": written[-1],
                "frames": len(written), "gpu": r.gpu}
    except (ValueError, OSError, RuntimeError) as e:
        return {"input": f"{scene} frames {start}-{stop - 1}", "error": str(e)}


class _Parser(argparse.ArgumentParser):
    """Usage errors exit 1, as the CLI's do (argparse's own choice is 2)."""

    def error(self, message):
        self.print_usage(sys.stderr)
        print(f"{self.prog}: {message}", file=sys.stderr)
        sys.exit(1)


def _operator_options(argv):
    """Splits the tonemap options of the library (--key 0.3, --sigma-s 12, --human) out of
    argv: (the rest of argv, their keywords)."""
    import chiaro

    names = {n.replace(" ", "-"): n for n in chiaro.tonemap_option_names()}
    flags = set(chiaro.tonemap_option_flags())
    rest, params, i = [], {}, 0
    while i < len(argv):
        a = argv[i]
        key = a[2:].split("=", 1)[0] if a.startswith("--") else None
        if key in names:
            name = names[key]
            if name in flags:
                value = a.split("=", 1)[1].lower() if "=" in a else "true"
                if value not in ("true", "false", "1", "0", "yes", "no"):
                    raise SystemExit(f"chiaro.batch: --{key} takes no value, or =true/=false")
                params[name.replace(" ", "_")] = value in ("true", "1", "yes")
            else:
                if "=" in a:
                    value = a.split("=", 1)[1]
                elif i + 1 < len(argv):
                    i += 1
                    value = argv[i]
                else:
                    raise SystemExit(f"chiaro.batch: --{key} needs a value")
                try:
                    params[name.replace(" ", "_")] = float(value)
                except ValueError:
                    params[name.replace(" ", "_")] = value
        else:
            rest.append(a)
        i += 1
    return rest, params


def _parser():
    p = _Parser(
        prog="python3 -m chiaro.batch",
        description="Run chiaro's batches (tonemap, ao-bake, render) as tasks on a Dask cluster: a "
        "LocalCluster by default, or --scheduler tcp://HOST:PORT.",
        epilog="Exit codes: 0 ok, 1 usage error, 2 a file failed. See docs/distributed.md.",
    )
    sub = p.add_subparsers(dest="command", required=True)

    def common(s):
        s.add_argument("inputs", nargs="+", help="files, or glob patterns ('in/*.exr')")
        s.add_argument("outdir", help="the folder for the outputs (made if missing)")
        s.add_argument("--suffix", default="", help="added to each output's stem")
        s.add_argument("--skip-existing", action="store_true",
                       help="leave inputs whose output exists alone (resume a batch)")
        s.add_argument("--scheduler", help="address of a running Dask scheduler "
                       "(tcp://HOST:PORT); default: a LocalCluster on this machine")
        s.add_argument("--workers", type=int, default=0,
                       help="LocalCluster: worker processes (default: one per core)")
        s.add_argument("--retries", type=int, default=2,
                       help="times Dask re-runs a task that raised an unexpected error (a task "
                       "whose worker died is re-run on another by Dask itself, up to its "
                       "distributed.scheduler.allowed-failures)")
        s.add_argument("-q", "--quiet", action="store_true", help="print nothing but errors")
        s.add_argument("--progress", action="store_true",
                       help="a line per file even when stderr is not a terminal")

    t = sub.add_parser(
        "tonemap", help="tone-map HDR images (the options of `chiaro tonemap`)",
        description="Tone-map every input into OUTDIR/<stem><suffix>.<format>. The "
        "operator's options are those of `chiaro tonemap` (--key 0.3, --sigma-s 12, "
        "--human ...).")
    common(t)
    t.add_argument("--op", default="reinhard", help="operator (`chiaro operators`)")
    t.add_argument("--format", default="png", choices=_INTEGER_FORMATS + _FLOAT_FORMATS)
    t.add_argument("--bits", type=int, help="8 or 16 (PNG, TIFF; default 8, 16 for --display "
                   "pq|hlg)")
    t.add_argument("--gamma", type=float, help="a power law 1/G instead of sRGB")
    t.add_argument("--srgb", action="store_true", help="sRGB-encode float outputs too")
    t.add_argument("--dither", default="none", choices=("none", "ordered", "blue-noise"))
    t.add_argument("--display", default="sdr", choices=("sdr", "pq", "hlg"))
    t.add_argument("--peak-nits", type=float, default=1000.0)
    t.add_argument("--png-compression", type=int, default=6)
    t.add_argument("--quality", type=int, default=95, help="JPEG quality 1-100")
    t.add_argument("--half", action="store_true", help="half-float EXR")

    a = sub.add_parser("ao-bake", help="bake per-vertex AO of meshes (as `chiaro ao bake`)")
    common(a)
    a.add_argument("--format", default="ply", choices=("ply", "glb", "gltf"))
    a.add_argument("--samples", type=int, default=64)
    a.add_argument("--max-distance", default="inf", help="'inf', 'local' or a number")
    a.add_argument("--falloff", default="none", choices=("none", "linear", "smooth"))
    a.add_argument("--sampler", default="sobol", choices=("sobol", "random"))
    a.add_argument("--seed", type=int, default=0)
    a.add_argument("--crease", type=float, default=180.0)
    a.add_argument("--ascii", action="store_true")
    a.add_argument("--bent-normals", action="store_true")

    r = sub.add_parser(
        "render", help="render a camera path's frames on the GPU (as `chiaro render`)",
        description="Render FRAMES frames of SCENE along its camera path into "
        "OUTDIR/frame_NNNN.png, split into ranges of --chunk frames, one task each; a "
        "worker keeps its EGL context and scene between its ranges.")
    r.add_argument("scene", help="'builtin', a glTF file or a mesh")
    r.add_argument("outdir", help="the folder for the frames (made if missing)")
    r.add_argument("--frames", type=int, required=True)
    r.add_argument("--chunk", type=int, default=0,
                   help="frames per task (default: the frames split in 4 per worker)")
    r.add_argument("--fps", type=float, default=25.0)
    r.add_argument("--preroll", type=float, default=2.0,
                   help="seconds rendered before a range, unsaved, so that the eye's "
                   "adaptation is carried into it (0: each range starts adapted at once)")
    r.add_argument("--width", type=int, default=640)
    r.add_argument("--height", type=int, default=360)
    r.add_argument("--op", default="reinhard")
    r.add_argument("--ev100", type=float, help="manual exposure (no auto exposure)")
    r.add_argument("--no-adaptation", action="store_true",
                   help="each frame exposed for itself: ranges equal a single process's")
    r.add_argument("--no-bloom", action="store_true")
    r.add_argument("--scheduler")
    r.add_argument("--workers", type=int, default=0)
    r.add_argument("--retries", type=int, default=2, help="as for tonemap")
    r.add_argument("--skip-existing", action="store_true",
                   help="leave ranges whose frames all exist alone")
    r.add_argument("-q", "--quiet", action="store_true")
    r.add_argument("--progress", action="store_true")
    return p


def _expand(patterns):
    files = []
    for pat in patterns:
        matches = sorted(glob.glob(pat)) if glob.has_magic(pat) else [pat]
        if not matches:
            raise SystemExit(f"chiaro.batch: {pat}: no file matches")
        files += matches
    return files


def _run(args, task, calls):
    """Runs task(*call) for every call on the cluster; prints failures as they come.
    Returns (results, the number of workers)."""
    from dask.distributed import Client, LocalCluster, as_completed

    cluster = client = None
    try:
        if args.scheduler:
            client = Client(args.scheduler)
        else:
            cluster = LocalCluster(n_workers=args.workers or os.cpu_count(),
                                   threads_per_worker=1, processes=True,
                                   dashboard_address=None)
            client = Client(cluster)
        verbose = not args.quiet and (args.progress or sys.stderr.isatty())
        futures = {client.submit(task, *call, pure=False, retries=args.retries,
                                 key=f"chiaro-{args.command}-{n}-{uuid.uuid4().hex[:8]}"): call
                   for n, call in enumerate(calls)}
        results, done = [], 0
        for fut in as_completed(futures):
            try:
                r = fut.result()
            except Exception as e:  # noqa: BLE001 (a crash, KilledWorker …: this call only)
                call = futures[fut]
                what = call[0] if args.command != "render" else f"{call[0]} frames {call[1]}-{call[2] - 1}"
                r = {"input": what, "error": f"{what}: {type(e).__name__}: {e}"}
            results.append(r)
            done += 1
            if "error" in r:
                print(f"chiaro.batch: {r['error']}", file=sys.stderr)
            elif verbose:
                print(f"[{done}/{len(calls)}] {r['input']} -> {r['output']}", file=sys.stderr)
        workers = len(client.scheduler_info().get("workers", {}))
        return results, workers
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()


def _render(args):
    if args.frames < 1:
        print("chiaro.batch: --frames must be at least 1", file=sys.stderr)
        return 1
    args.outdir = os.path.abspath(args.outdir)
    if not args.scene.startswith("builtin"):
        args.scene = os.path.abspath(args.scene)
    workers = args.workers or os.cpu_count()
    chunk = args.chunk or max(1, -(-args.frames // (4 * workers)))
    ranges = [(a, min(a + chunk, args.frames)) for a in range(0, args.frames, chunk)]
    if args.skip_existing:
        ranges = [(a, b) for a, b in ranges if not all(
            os.path.exists(os.path.join(args.outdir, f"frame_{f:04d}.png")) for f in range(a, b))]
    options = {"width": args.width, "height": args.height, "op": args.op,
               "ev100": args.ev100, "adaptation": not args.no_adaptation,
               "bloom": not args.no_bloom}
    os.makedirs(args.outdir, exist_ok=True)
    tmpdir = os.path.join(args.outdir, f".chiaro-batch-{uuid.uuid4().hex[:12]}")
    os.makedirs(tmpdir)
    preroll = int(round(args.preroll * args.fps))
    start = time.perf_counter()
    try:
        results, n = _run(args, render_range,
                          [(args.scene, a, b, args.frames, args.fps, preroll, options,
                            args.outdir, tmpdir) for a, b in ranges])
    finally:
        shutil.rmtree(tmpdir, ignore_errors=True)
    seconds = time.perf_counter() - start
    failed = [r["input"] for r in results if "error" in r]
    frames = sum(r.get("frames", 0) for r in results)
    if not args.quiet:
        gpus = sorted({r["gpu"] for r in results if "gpu" in r})
        print(f"{args.scene}: {frames} frames in {len(ranges)} ranges -> {args.outdir} in "
              f"{seconds:.2f} s on {n} Dask workers ({', '.join(gpus) or 'no GPU'}); "
              f"{len(failed)} ranges failed", file=sys.stderr)
    return 2 if failed else 0


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    params = {}
    if argv and argv[0] == "tonemap":
        argv, params = _operator_options(argv)
    args = _parser().parse_args(argv)
    if args.command == "render":
        return _render(args)
    inputs = [i if i.startswith("builtin:") else os.path.abspath(i)
              for i in _expand(args.inputs)]
    args.outdir = os.path.abspath(args.outdir)  # the same path on every worker
    real_inputs = {os.path.realpath(i): i for i in inputs if not i.startswith("builtin:")}

    outputs, by_output = [], {}
    for inp in inputs:
        out = output_path(inp, args.outdir, args.suffix, args.format)
        key = os.path.normpath(out)
        if key in by_output:
            print(f"chiaro.batch: {by_output[key]} and {inp} would both write {out} "
                  "(add --suffix, or batch them separately)", file=sys.stderr)
            return 1
        by_output[key] = inp
        if os.path.realpath(out) in real_inputs:
            print(f"chiaro.batch: {out}: output would overwrite the input "
                  f"{real_inputs[os.path.realpath(out)]}", file=sys.stderr)
            return 1
        outputs.append(out)
    todo = [(i, o) for i, o in zip(inputs, outputs)
            if not (args.skip_existing and os.path.exists(o))]
    skipped = len(inputs) - len(todo)
    tmpdir = os.path.join(args.outdir, f".chiaro-batch-{uuid.uuid4().hex[:12]}")

    if args.command == "tonemap":
        encode = {"bits": args.bits, "gamma": args.gamma, "dither": args.dither,
                  "display": args.display, "peak_nits": args.peak_nits}
        write = {"png_compression": args.png_compression, "quality": args.quality,
                 "half": args.half, "srgb": args.srgb, "bits": args.bits or 8,
                 "gamma": args.gamma, "display": args.display, "peak_nits": args.peak_nits}
        # The operator and its options checked once, here, not in every task.
        import numpy as np

        import chiaro

        try:
            probe = {k: v for k, v in params.items() if k != "max_pixels"}
            chiaro.tonemap(np.ones((1, 1, 3), np.float32), args.op, encode=True, **encode,
                           **probe)
        except ValueError as e:
            print(f"chiaro.batch: {e}", file=sys.stderr)
            return 1
        task, extra = tonemap_file, (tmpdir, args.op, params, encode, write)
    else:
        bake = {"samples": args.samples, "falloff": args.falloff, "sampler": args.sampler,
                "seed": args.seed, "crease": args.crease, "ascii": args.ascii,
                "bent_normals": args.bent_normals}
        try:
            bake["max_distance"] = float(args.max_distance)
        except ValueError:
            bake["max_distance"] = args.max_distance
        task, extra = ao_bake_file, (tmpdir, bake)

    os.makedirs(args.outdir, exist_ok=True)
    os.makedirs(tmpdir)
    start = time.perf_counter()
    try:
        results, workers = _run(args, task, [(i, o, *extra) for i, o in todo])
    finally:
        shutil.rmtree(tmpdir, ignore_errors=True)
    seconds = time.perf_counter() - start

    failed = [r["input"] for r in results if "error" in r]
    written = len(results) - len(failed)
    if not args.quiet:
        work = (f"{sum(r.get('pixels', 0) for r in results) * 1e-6:.3g} Mpixel"
                if args.command == "tonemap"
                else f"{sum(r.get('rays', 0) for r in results) * 1e-6:.3g} M rays")
        print(f"{len(inputs)} files -> {args.outdir}: {written} written, {skipped} skipped, "
              f"{len(failed)} failed; {work} in {seconds:.2f} s on {workers} Dask workers",
              file=sys.stderr)
    if failed:
        print(f"chiaro.batch: {len(failed)} of {len(inputs)} files failed: {', '.join(failed)}",
              file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    # Run as chiaro.batch, not __main__, so the tasks pickle by reference and every worker
    # imports the same functions.
    from chiaro.batch import main as _main

    sys.exit(_main())
