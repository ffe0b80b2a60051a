"""Points per second of one sweep on each engine: the CLI's threads, drillbond.sweep() on threads,
on a Dask LocalCluster (worker processes over loopback) and as Slurm-style shards (one process per
shard, run side by side here). Not a test: docs/distributed.md quotes its output.

    PYTHONPATH=build/python /usr/bin/python3 bench/sweep_throughput.py [build/app/drillbond] [points]
"""
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

import drillbond

here = os.path.dirname(os.path.abspath(__file__))
cli = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "build", "app", "drillbond")
points = int(sys.argv[2]) if len(sys.argv) > 2 else 40
model = os.path.join(here, "..", "models", "single_span_contact.xml")
wob = np.linspace(100e3, 400e3, points)
cli_range = f"WOB=100e3:400e3:{points}"
metrics = {"peak_force": "max_abs(F_c)", "impacts": "final(impacts)"}
cores = os.cpu_count()


def report(engine, seconds):
    print(f"{engine:<44} {points / seconds:7.1f} points/s  ({seconds:.2f} s for {points})", flush=True)


def timed(fn):
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def main():
    print(f"single_span_contact.xml, simulate (10 s of model time, 1 ms output), {points} points, "
          f"{cores} cores, load average {os.getloadavg()[0]:.1f}")
    drillbond.sweep(model, ranges={"WOB": wob[:4]}, analysis="simulate", metrics=metrics)  # warm-up, not timed
    with tempfile.TemporaryDirectory() as tmp:
        metric_args = [a for n, e in metrics.items() for a in ("--metric", f"{n}={e}")]
        for j in (1, 2):
            report(f"CLI drillbond sweep -j {j}", timed(lambda: subprocess.run(
                [cli, "sweep", model, "--range", cli_range, "--analysis", "simulate", *metric_args, "-j", str(j), "-q",
                 "--no-plots", "-o", os.path.join(tmp, f"cli{j}")], check=True)))
        for threads in (1, 2):
            report(f"drillbond.sweep(threads={threads})", timed(lambda: drillbond.sweep(
                model, ranges={"WOB": wob}, analysis="simulate", metrics=metrics, threads=threads)))
        shard_cmd = lambda k, n: [cli, "sweep", model, "--range", cli_range, "--analysis", "simulate", *metric_args,
                                  "--shard", f"{k}/{n}", "-j", "1", "-q", "--no-plots", "-o", os.path.join(tmp, "shards")]
        def shards(n):
            procs = [subprocess.Popen(shard_cmd(k, n)) for k in range(1, n + 1)]
            assert all(p.wait() == 0 for p in procs)
            subprocess.run([cli, "merge", *[os.path.join(tmp, "shards", f"sweep.shard-{k}-of-{n}.csv") for k in range(1, n + 1)],
                            "-o", os.path.join(tmp, "shards", "sweep.csv")], check=True, capture_output=True)
        report("Slurm-style: 2 shard processes + merge", timed(lambda: shards(2)))
        try:
            from distributed import Client, LocalCluster
        except ImportError:
            print("dask.distributed not installed: no Dask numbers")
            return
        t0 = time.perf_counter()
        with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None) as cluster, \
                Client(cluster) as client:
            start = time.perf_counter() - t0
            client.run(lambda: __import__("drillbond"))
            report("Dask LocalCluster 2 workers x 1 thread", timed(lambda: drillbond.sweep(
                model, ranges={"WOB": wob}, analysis="simulate", metrics=metrics, client=client)))
            report("  same, second sweep (model cached)", timed(lambda: drillbond.sweep(
                model, ranges={"WOB": wob}, analysis="simulate", metrics=metrics, client=client)))
        print(f"  (cluster start: {start:.1f} s, not counted)")


# Dask's worker processes start by importing this file again: the guard keeps them from rerunning it.
if __name__ == "__main__":
    main()
