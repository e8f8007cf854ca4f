"""python3 -m chiaro.batch: a Dask LocalCluster batch writes what the CLI's batch writes, and
a batch on a cluster that loses a worker mid-way still completes, with no partial file."""
import json
import os
import signal
import subprocess
import sys
import time

import pytest

import chiaro
from conftest import hdr_ramp

pytest.importorskip("distributed")


def batch(*args, timeout=300):
    return subprocess.run([sys.executable, "-m", "chiaro.batch", *map(str, args)],
                          capture_output=True, text=True, timeout=timeout)


def frames(d, n, w=128, h=96):
    d.mkdir(exist_ok=True)
    for i in range(n):
        chiaro.write_image(d / f"f{i:02d}.exr", hdr_ramp(w, h, base=1e-3 * (i + 1), seed=i))
    return sorted(d.glob("*.exr"))


def test_local_cluster_equals_the_cli_batch(tmp, cli):
    files = frames(tmp / "in", 5)
    (tmp / "in" / "f02.exr").write_bytes(b"truncated")  # one bad file among five
    r = batch("tonemap", str(tmp / "in" / "*.exr"), tmp / "dask", "--op", "drago",
              "--bias", "0.8", "--workers", "2")
    assert r.returncode == 2, r.stderr
    errors = [l for l in r.stderr.splitlines() if l.startswith("chiaro.batch:")]
    assert len(errors) == 2 and "f02.exr" in errors[0], r.stderr
    assert "4 written, 0 skipped, 1 failed" in r.stderr
    c = cli("tonemap", *files, "-o", tmp / "cli", "--op", "drago", "--bias", "0.8", check=False)
    assert c.returncode == 2
    names = sorted(p.name for p in (tmp / "dask").iterdir())
    assert names == ["f00.png", "f01.png", "f03.png", "f04.png"]  # no temporary folder left
    for n in names:
        assert (tmp / "dask" / n).read_bytes() == (tmp / "cli" / n).read_bytes(), n
    # Resuming runs only what is missing (the bad file, which fails again).
    r = batch("tonemap", str(tmp / "in" / "*.exr"), tmp / "dask", "--op", "drago",
              "--bias", "0.8", "--workers", "1", "--skip-existing")
    assert "0 written, 4 skipped, 1 failed" in r.stderr, r.stderr


def test_ao_bake_on_the_cluster_equals_the_cli(tmp, cli):
    r = batch("ao-bake", "builtin:demo", "builtin:bumpy-sphere", tmp / "out", "--samples", "8",
              "--seed", "2", "--workers", "2")
    assert r.returncode == 0, r.stderr
    for name in ("demo", "bumpy-sphere"):
        cli("ao", "bake", f"builtin:{name}", "-o", tmp / f"{name}.ply", "--samples", "8",
            "--seed", "2", "-q")
        assert (tmp / "out" / f"{name}.ply").read_bytes() == (tmp / f"{name}.ply").read_bytes()


def test_usage_errors_exit_one(tmp):
    r = batch("tonemap", str(tmp / "nothing-*.exr"), tmp / "o")
    assert r.returncode != 0 and "no file matches" in r.stderr
    r = batch("tonemap", "--format", "bmp", "a.exr", tmp / "o")
    assert r.returncode == 1
    files = frames(tmp / "in", 2)
    # Options checked once in the client: no task runs, no folder is made.
    r = batch("tonemap", *files, tmp / "o", "--key", "2")
    assert r.returncode == 1 and "key must be within" in r.stderr, r.stderr
    assert not (tmp / "o").exists()
    # An output that would replace an input.
    r = batch("tonemap", *files, tmp / "in", "--format", "exr")
    assert r.returncode == 1 and "would overwrite the input" in r.stderr, r.stderr
    assert chiaro.read_image(files[0]).shape == (96, 128, 3)


def test_a_worker_killed_mid_batch_loses_nothing(tmp, cli):
    files = frames(tmp / "in", 20, 768, 512)
    cli("tonemap", *files, "-o", tmp / "reference", "--op", "reinhard-local")
    env = dict(os.environ)
    sched_file = tmp / "scheduler.json"
    procs = []
    try:
        procs.append(subprocess.Popen(
            ["dask", "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
             "--scheduler-file", str(sched_file)],
            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        for _ in range(300):
            if sched_file.exists() and sched_file.stat().st_size > 0:
                break
            time.sleep(0.1)
        address = json.loads(sched_file.read_text())["address"]
        workers = [subprocess.Popen(
            ["dask", "worker", address, "--nthreads", "1", "--no-nanny", "--no-dashboard",
             "--name", f"w{k}"], env=env, stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL) for k in range(2)]
        procs += workers
        run = subprocess.Popen(
            [sys.executable, "-m", "chiaro.batch", "tonemap", str(tmp / "in" / "*.exr"),
             str(tmp / "out"), "--op", "reinhard-local", "--scheduler", address],
            env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        # Kill one worker once a few outputs exist, the batch still running.
        deadline = time.time() + 120
        while time.time() < deadline:
            done = list((tmp / "out").glob("*.png")) if (tmp / "out").exists() else []
            if len(done) >= 3:
                break
            time.sleep(0.02)
        assert run.poll() is None, "the batch finished before a worker could be killed"
        workers[0].send_signal(signal.SIGKILL)
        out, err = run.communicate(timeout=300)
        assert run.returncode == 0, err
    finally:
        for p in procs:
            if p.poll() is None:
                p.terminate()
        for p in procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
    names = sorted(p.name for p in (tmp / "out").iterdir())
    assert names == sorted(p.name for p in (tmp / "reference").iterdir())  # 20, nothing else
    for n in names:
        assert (tmp / "out" / n).read_bytes() == (tmp / "reference" / n).read_bytes(), n
