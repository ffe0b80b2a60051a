"""drillbond.sweep(): a parameter grid on local threads or a Dask cluster, as the CLI's sweep.csv.

Every engine computes a point with the same C++ code (SweepPlan, as `drillbond sweep` does), so
the cells are the same text; the driver collects rows by point index, appends them to
OUT/sweep.partial.csv as they arrive (a rerun resumes from it) and writes OUT/sweep.csv in point
order when every point is done. See docs/python.md and docs/distributed.md.
"""
import io
import math
import os

import numpy as np

from . import _core
from .errors import SweepError

# Per process: plan arguments -> SweepPlan. A Dask worker parses and checks the model once and
# reuses it for every chunk of points it is given (a point is still built with its own values).
_PLANS = {}
_PLANS_KEPT = 4


def _plan_for(args):
    path = args[0]
    st = os.stat(path)
    key = (st.st_mtime_ns, st.st_size, repr(args))
    plan = _PLANS.get(key)
    if plan is None:
        if len(_PLANS) >= _PLANS_KEPT:
            _PLANS.pop(next(iter(_PLANS)))
        plan = _PLANS[key] = _core.SweepPlan(*args)
    return plan


def _run_chunk(args, indices):
    """Dask task: one chunk of points on this worker, one thread (Dask runs tasks side by side).

    Returns (rows, failures): the CSV cells of each point done, and (point, message) for each
    point whose model could not be built; the driver retries those.
    """
    rows, failures, pending = _plan_for(args).compute(list(indices), 1)
    if pending is not None:
        raise pending
    return rows, failures


def _point_of(line):
    return int(line.split(",", 1)[0])


def _read_rows(path, comment, header):
    """Rows {point: line} of an earlier run of the same sweep (complete or partial file)."""
    rows = {}
    seen_comment = seen_header = False
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            line = line.rstrip("\r\n")
            if line.startswith("# drillbond sweep:"):
                if line != comment:
                    raise ValueError(f"{path}:{number}: from another sweep ({line[2:]}, this one: {comment[2:]}); "
                                     "use another out folder or remove the file")
                seen_comment = True
                continue
            if not line or line.startswith("#"):
                continue
            if not seen_header:
                if line != header:
                    raise ValueError(f"{path}:{number}: header differs from this sweep's\n  {line}\n  {header}\n"
                                     "use another out folder or remove the file")
                seen_header = True
                continue
            rows[_point_of(line)] = line
    if rows and not seen_comment:
        raise ValueError(f"{path}: records no total_points, so it cannot be checked against this sweep")
    return rows


class _PartialFile:
    """OUT/sweep.partial.csv: rows appended and flushed as they arrive, in completion order."""

    def __init__(self, path, comment, header):
        self.path = path
        fresh = not os.path.exists(path)
        self.f = open(path, "a", encoding="utf-8")
        if fresh:
            self.f.write(f"{comment}\n{header}\n")
            self.f.flush()

    def write(self, lines):
        for line in lines:
            self.f.write(line + "\n")
        self.f.flush()

    def close(self):
        self.f.close()


def _write_atomic(path, text):
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, path)


def sweep(path, ranges, analysis="modes", metrics=None, client=None, *, set=None,  # noqa: A002
          modes=5, out=None, threads=None, chunk_size=None, retries=2):
    """Run a model over the Cartesian grid of `ranges` ({name: [values...]}, first name slowest).

    Returns a pandas DataFrame with the columns and rows of the CLI's sweep.csv (the same cells:
    `pandas.read_csv(".../sweep.csv", comment="#")` of `drillbond sweep` equals it). Arguments as
    `drillbond sweep`: analysis "modes" or "simulate", metrics {name: "FUNC(column)"} (simulate),
    set {name: value} fixed overrides, modes = modes per point.

    client: a dask.distributed.Client to run the points on its workers in chunks of `chunk_size`
    (default: about four chunks per worker thread); None runs them on `threads` local threads
    (default: all cores). A point that fails is retried `retries` times (Dask also retries a chunk
    whose task fails or whose worker is lost); points that fail every time are reported by raising
    SweepError after all other points are done. out: a folder for sweep.partial.csv (appended as
    points finish) and sweep.csv (when all are done); rows already in either are not computed again.
    """
    import pandas as pd

    path = os.path.abspath(os.fspath(path))
    range_list = [(str(name), [float(v) for v in np.atleast_1d(np.asarray(values, dtype=float))])
                  for name, values in ranges.items()]
    metric_list = [(str(name), str(expr)) for name, expr in (metrics or {}).items()]
    from . import _set_strings

    args = (path, range_list, str(analysis), metric_list, _set_strings(set), int(modes))
    plan = _core.SweepPlan(*args)  # a bad model, range or metric fails here, before any work
    comment, header, total = plan.comment, ",".join(plan.header), plan.total_points

    rows = {}
    final_path = partial_path = None
    if out is not None:
        out = os.fspath(out)
        os.makedirs(out, exist_ok=True)
        final_path, partial_path = os.path.join(out, "sweep.csv"), os.path.join(out, "sweep.partial.csv")
        for existing in (final_path, partial_path):
            if os.path.exists(existing):
                rows.update(_read_rows(existing, comment, header))
    todo = [p for p in range(total) if p not in rows]
    partial = _PartialFile(partial_path, comment, header) if partial_path and todo else None
    attempts = {}
    failures = {}

    def record(got, failed):
        lines = [",".join(cells) for cells in got]
        for line in lines:
            rows[_point_of(line)] = line
        if partial:
            partial.write(lines)
        again = []
        for point, message in failed:
            attempts[point] = attempts.get(point, 0) + 1
            if attempts[point] <= retries:
                again.append(point)
            else:
                failures[point] = message
        return again

    def give_up(points, message, tries):  # a Dask task that failed on every try: all its points
        for point in points:
            attempts[point] = attempts.get(point, 0) + tries
            failures[point] = message

    try:
        if client is None:
            _run_local(plan, todo, threads or os.cpu_count() or 1, chunk_size, record)
        else:
            _run_dask(client, args, todo, chunk_size, retries, record, give_up)
    finally:
        if partial:
            partial.close()

    text = f"{comment}\n{header}\n" + "".join(rows[p] + "\n" for p in sorted(rows))
    df = pd.read_csv(io.StringIO(text), comment="#")
    df.attrs["total_points"] = total
    df.attrs["units"] = {name: plan.parameter_unit(name) for name, _ in range_list}
    if failures:
        raise SweepError(failures, df, partial_path, {p: attempts.get(p, 1) for p in failures})
    if final_path and (todo or not os.path.exists(final_path)):  # also when the partial file had every row
        _write_atomic(final_path, text)
    if partial_path and os.path.exists(partial_path):
        os.remove(partial_path)
    return df


def _run_local(plan, todo, threads, chunk_size, record):
    # Chunks of a few points per thread: each chunk's rows reach the partial file when it ends,
    # and a Ctrl-C returns the rows done so far before it is raised.
    chunk = chunk_size or 4 * threads
    queue = list(todo)
    while queue:
        again = []
        for start in range(0, len(queue), chunk):
            got, failed, pending = plan.compute(queue[start:start + chunk], threads)
            again += record(got, failed)
            if pending is not None:
                raise pending
        queue = again


def _run_dask(client, args, todo, chunk_size, retries, record, give_up):
    from distributed import as_completed

    workers_threads = sum(client.nthreads().values()) or 1
    chunk = chunk_size or max(1, min(64, math.ceil(len(todo) / (4 * workers_threads))))
    chunk_of = {}

    def submit(points):
        future = client.submit(_run_chunk, args, points, retries=retries, pure=False)
        chunk_of[future] = points
        return future

    futures = as_completed([submit(todo[s:s + chunk]) for s in range(0, len(todo), chunk)])
    try:
        for future in futures:
            points = chunk_of.pop(future)
            if future.status != "finished":  # the task failed on every try (or its workers died)
                give_up(points, repr(future.exception()), retries + 1)
                continue
            got, failed = future.result()
            for point in record(got, failed):
                futures.add(submit([point]))
            future.release()
    except BaseException:
        client.cancel(list(chunk_of))
        raise
