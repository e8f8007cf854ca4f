"""python3 -m chiaro.batch: chiaro's batches as tasks on a Dask cluster.

    python3 -m chiaro.batch tonemap 'in/*.exr' OUTDIR [tonemap options] [--scheduler ADDR]
    python3 -m chiaro.batch ao-bake 'assets/*.obj' OUTDIR [--samples N ...] [--scheduler ADDR]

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
        # As the CLI: without nits_per_unit, an EXR's whiteLuminance sets the units.
        if "nits_per_unit" not in params:
            white = chiaro.read_image_info(inp).get("white_luminance")
            if white:
                params["nits_per_unit"] = white
        image = chiaro.read_image(inp)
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
                params[name.replace(" ", "_")] = True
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
        description="Run chiaro's batches (tonemap, ao-bake) as tasks on a Dask cluster: a "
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
                       help="times Dask re-runs a task whose worker failed it")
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
    t.add_argument("--bits", type=int, default=8, help="8 or 16 (PNG, TIFF)")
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
    return p


def _expand(patterns):
    files = []
    for pat in patterns:
        matches = sorted(glob.glob(pat)) if glob.has_magic(pat) else [pat]
        if not matches:
            raise SystemExit(f"chiaro.batch: {pat}: no file matches")
        files += matches
    return files


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    params = {}
    if argv and argv[0] == "tonemap":
        argv, params = _operator_options(argv)
    args = _parser().parse_args(argv)
    inputs = _expand(args.inputs)

    outputs, by_output = [], {}
    for inp in inputs:
        out = output_path(inp, args.outdir, args.suffix, args.format)
        key = os.path.normpath(out)
        if key in by_output:
            print(f"chiaro.batch: {by_output[key]} and {inp} would both write {out} "
                  "(add --suffix, or batch them separately)", file=sys.stderr)
            return 1
        by_output[key] = inp
        outputs.append(out)
    todo = [(i, o) for i, o in zip(inputs, outputs)
            if not (args.skip_existing and os.path.exists(o))]
    skipped = len(inputs) - len(todo)
    os.makedirs(args.outdir, exist_ok=True)
    tmpdir = os.path.join(args.outdir, f".chiaro-batch-{uuid.uuid4().hex[:12]}")
    os.makedirs(tmpdir)

    if args.command == "tonemap":
        encode = {"bits": args.bits, "gamma": args.gamma, "dither": args.dither,
                  "display": args.display, "peak_nits": args.peak_nits}
        write = {"png_compression": args.png_compression, "quality": args.quality,
                 "half": args.half, "srgb": args.srgb, "bits": args.bits}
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

    from dask.distributed import Client, LocalCluster, as_completed

    start = time.perf_counter()
    cluster = None
    try:
        if args.scheduler:
            client = Client(args.scheduler)
        else:
            cluster = LocalCluster(n_workers=args.workers or os.cpu_count(),
                                   threads_per_worker=1, processes=True,
                                   dashboard_address=None)
            client = Client(cluster)
        verbose = not args.quiet and (args.progress or sys.stderr.isatty())
        futures = [client.submit(task, inp, out, *extra, pure=False, retries=args.retries,
                                 key=f"chiaro-{args.command}-{n}-{uuid.uuid4().hex[:8]}")
                   for n, (inp, out) in enumerate(todo)]
        results, done = [], 0
        for fut in as_completed(futures):
            r = fut.result()
            results.append(r)
            done += 1
            if "error" in r:
                print(f"chiaro.batch: {r['error']}", file=sys.stderr)
            elif verbose:
                print(f"[{done}/{len(todo)}] {r['input']} -> {r['output']}", file=sys.stderr)
        workers = len(client.scheduler_info().get("workers", {}))
        client.close()
    finally:
        if cluster is not None:
            cluster.close()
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
