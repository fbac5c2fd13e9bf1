# vbi.SweepTable (what vbi.sweep(case, vary=...) returns) and the Dask path of vbi.sweep. This
# file is embedded in the vbi module when it is built and runs in the module's namespace, so
# that Dask's workers find vbi._dask_task by name when they import vbi.

import csv as _csv
import io as _io
import math as _math
import sys as _sys
import uuid as _uuid


class SweepTable:
    """A sweep's table: the CLI's sweep.csv for the same grid, one row per grid point in grid
    order (the first varied key slowest). Columns: the varied keys' SI values, "status", every
    scalar of the run summaries (NaN where a run has none) and "message" (why a point failed).

    table["midspan_impact_factor"] is a float64 array, table["status"] a list of str;
    table.row(i) a dict; table.failed() the rows whose status is not "ok"; table.to_csv() the
    text of sweep.csv, byte for byte; table.to_pandas() a DataFrame (pandas is not required)."""

    def __init__(self, text):
        self._text = text
        reader = _csv.reader(_io.StringIO(text))
        self.columns = next(reader)
        status = self.columns.index("status")
        message = len(self.columns) - 1
        self._text_columns = (status, message)
        self.rows = [
            tuple(v if j in self._text_columns else float(v) for j, v in enumerate(row)) for row in reader
        ]

    def __len__(self):
        return len(self.rows)

    def __iter__(self):
        return (dict(zip(self.columns, r)) for r in self.rows)

    def __contains__(self, column):
        return column in self.columns

    def __getitem__(self, column):
        try:
            j = self.columns.index(column)
        except ValueError:
            raise KeyError(f"{column} is not a column of the sweep (columns: {', '.join(self.columns)})") from None
        values = [r[j] for r in self.rows]
        if j in self._text_columns:
            return values
        import numpy

        return numpy.array(values, dtype=float)

    def row(self, i):
        return dict(zip(self.columns, self.rows[i]))

    def failed(self):
        return [row for row in self if row["status"] != "ok"]

    def to_csv(self, path=None):
        """The text of sweep.csv; with a path, written there."""
        if path is None:
            return self._text
        with open(path, "w", encoding="utf-8", newline="") as f:
            f.write(self._text)
        return None

    def to_pandas(self):
        import pandas

        return pandas.DataFrame(self.rows, columns=self.columns)

    def stats(self, over=None):
        """The statistics of every scalar across the varied key `over` (default: "profile.seed"
        if varied, else the only key), grouped by the other keys, as the CLI's stats.csv has
        them (vbi sweep --stats): a list of dicts with the other keys' values, "quantity",
        "runs", "n", "mean", "std", "min", "p5", "p50", "p95" and "max". Only "ok" points
        with a finite value count; std is the sample one; the p-% points are
        numpy.percentile's defaults (linear, type 7). Computed from this table's values (12
        significant digits), so they agree with the CLI's to ~1e-12."""
        header, rows = _stats_rows(self, over)
        texts = {"quantity"}
        counts = {"runs", "n"}
        return [{h: (v if h in texts else int(v) if h in counts else float(v)) for h, v in zip(header, r)}
                for r in rows]

    def stats_csv(self, over=None):
        """stats.csv's text for this sweep (see stats)."""
        header, rows = _stats_rows(self, over)
        return "".join(",".join(r) + "\n" for r in [header] + rows)

    def __repr__(self):
        ok = sum(1 for r in self if r["status"] == "ok")
        return f"<vbi.SweepTable {len(self)} points ({ok} ok) x {len(self.columns)} columns>"


def _g12(v):
    return format(v, ".12g")  # as the CLI's fmt "{:.12g}" (nan, inf alike)


def _percentile(sorted_values, p):
    if not sorted_values:
        return float("nan")
    rank = p / 100.0 * (len(sorted_values) - 1)
    lo = int(rank // 1)
    hi = min(lo + 1, len(sorted_values) - 1)
    return sorted_values[lo] + (rank - lo) * (sorted_values[hi] - sorted_values[lo])


def _stats_rows(table, over):
    status = table.columns.index("status")
    keys = table.columns[:status]
    names = table.columns[status + 1:-1]
    if over is None:
        if "profile.seed" in keys:
            over = "profile.seed"
        elif len(keys) == 1:
            over = keys[0]
        else:
            raise ValueError(f"the sweep varies {', '.join(keys)}: say which key the statistics go across (over=KEY)")
    if over not in keys:
        raise ValueError(f"over={over!r}: not a varied key (the sweep varies {', '.join(keys)})")
    k_over = keys.index(over)
    others = [j for j in range(len(keys)) if j != k_over]
    groups = {}
    for row in table.rows:
        groups.setdefault(tuple(row[j] for j in others), []).append(row)
    header = [keys[j] for j in others] + ["quantity", "runs", "n", "mean", "std", "min", "p5", "p50", "p95", "max"]
    out = []
    for group, members in groups.items():
        prefix = [_g12(v) for v in group]
        for c, name in enumerate(names):
            values = sorted(r[status + 1 + c] for r in members
                            if r[status] == "ok" and r[status + 1 + c] == r[status + 1 + c]
                            and abs(r[status + 1 + c]) != float("inf"))
            n = len(values)
            nan = float("nan")
            mean = sum(values) / n if n else nan
            std = _math.sqrt(sum((v - mean) * (v - mean) for v in values) / (n - 1)) if n > 1 else nan
            stats = [mean, std, values[0] if n else nan, _percentile(values, 5), _percentile(values, 50),
                     _percentile(values, 95), values[-1] if n else nan]
            out.append(prefix + [name, str(len(members)), str(n)] + [_g12(v) for v in stats])
    return header, out


# How often a batch of points is tried on the cluster before vbi.sweep gives up on it.
_DASK_ATTEMPTS = 3


def _dask_task(case, points):
    # On a worker: case is the (source, text, overrides) that _dask_sweep scattered to it once.
    source, text, overrides = case
    return _run_point_batch(source, text, overrides, points)


def _dask_sweep(client, case, points, progress):
    """Runs the points' overrides as Dask tasks on the client's cluster; returns the rows
    (status, message, names, values) in grid order. The case travels to each worker once
    (scattered with broadcast); a task carries its points' overrides only. Points go in
    batches of consecutive grid points, about 8 tasks per worker (at least 1 point each), so
    that Dask's per-task cost is shared by several points and the workers stay balanced. A
    worker lost mid-sweep costs only its unfinished tasks, which the scheduler runs again
    elsewhere."""
    try:
        import distributed
    except ImportError as e:
        raise ImportError("vbi.sweep(client=...) needs dask.distributed (Debian: apt-get install python3-distributed)") from e
    total = len(points)
    workers = max(1, len(client.scheduler_info().get("workers", {})))
    batch = max(1, -(-total // (8 * workers)))
    token = _uuid.uuid4().hex[:12]
    shared = client.scatter(case, broadcast=True, hash=False)
    starts = list(range(0, total, batch))
    futures = [
        client.submit(_dask_task, shared, points[s:s + batch], key=f"vbi-points-{token}-{s}", pure=False)
        for s in starts
    ]
    where = {f.key: s for f, s in zip(futures, starts)}
    rows = [None] * total
    show = progress is None and _sys.stderr.isatty()
    finished = 0
    # A point's own failure comes back as its row (status and message); an exception from a
    # task is the cluster's (a worker lost with the task or the scattered case: KilledWorker,
    # CancelledError). Such a batch is submitted again, with the case itself rather than the
    # scattered copy, up to _DASK_ATTEMPTS times in all; then one exception names its points.
    attempts = {s: 1 for s in starts}
    lost = []
    pending = distributed.as_completed(futures)
    try:
        for future in pending:
            start = where[future.key]
            count = min(batch, total - start)
            try:
                rows[start:start + count] = future.result()
            except Exception as e:
                if attempts[start] < _DASK_ATTEMPTS:
                    attempts[start] += 1
                    again = client.submit(_dask_task, case, points[start:start + count],
                                          key=f"vbi-points-{token}-{start}-try{attempts[start]}", pure=False)
                    where[again.key] = start
                    futures.append(again)
                    pending.add(again)
                    continue
                lost.append((start, count, e))
                continue
            finished += count
            if progress is not None:
                progress(finished, total)
            elif show:
                print(f"\r\033[Ksweep: {finished}/{total} points", end="", file=_sys.stderr, flush=True)
    except BaseException:
        # Ctrl-C, or an exception from progress: the tasks not yet run are dropped. (A normal
        # end needs no cancel: the futures and the scattered case are released with them.)
        client.cancel([f for f in futures if not f.done()])
        raise
    finally:
        if show:
            print(file=_sys.stderr)
    if lost:
        indices = sorted(i for start, count, _ in lost for i in range(start, start + count))
        start, count, e = lost[0]
        raise RuntimeError(f"vbi.sweep: the Dask cluster lost grid points {indices} {_DASK_ATTEMPTS} times "
                           f"(last: {type(e).__name__}: {e}); the other points finished. Rerun those points, or the "
                           f"sweep on a healthier cluster") from e
    return rows
