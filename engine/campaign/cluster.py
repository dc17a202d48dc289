"""``fcp campaign``: the samples of a campaign (engine/campaign/design.py) on Dask.

By default a local Dask cluster of worker processes (one per available core, one thread each:
a sample is numpy/scipy bound and fcp runs BLAS single-threaded); ``--scheduler ADDRESS`` sends
the samples to an existing Dask cluster instead (every worker needs the same fcp installed and
the spec and procedure files at the same path); ``--scheduler synchronous`` runs them in this
process, one after the other.  dask and distributed are imported here only, so that no other
command pays for their import.

A progress bar shows on a terminal (stderr), nothing when stderr is not one.  A failing sample is
recorded with its seed and message; the others go on.  Ctrl-C (SIGINT) or SIGTERM cancels the
samples not yet done, closes the local cluster and exits 130 / 143, writing nothing.
"""
from __future__ import annotations

import json
import os
import sys
from pathlib import Path

import click

from fcp.campaign import design as campaigns
from fcp.errors import EXIT_INVALID_INPUT, InvalidInput, Problem, UsageError


def available_cores() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # macOS, Windows
        return max(1, os.cpu_count() or 1)


def run_campaign_command(spec: Path, out: Path | None, scheduler: str | None, workers: int | None,
                         sample: int | None, connect_timeout: float = 10.0) -> int:
    from fcp.run import interrupts

    campaign = campaigns.load_campaign(spec)
    spec_path = str(Path(spec).resolve())
    if sample is not None:
        if scheduler is not None or workers is not None or out is not None:
            raise UsageError("--sample runs one sample in this process: it takes no --scheduler, --workers or --out")
        campaigns.describe_sample(campaign, sample)  # a clear message for an index out of range
        record = campaigns.run_sample(spec_path, sample)
        click.echo(json.dumps(record, indent=1, sort_keys=True, default=campaigns._json_default))
        return 0 if record["status"] == "ok" else EXIT_INVALID_INPUT
    if workers is not None and scheduler is not None:
        raise UsageError("--workers sizes the local cluster: with --scheduler the cluster's own workers run the samples")
    out = Path(out) if out is not None else _default_out(campaign)
    if out.exists():
        raise InvalidInput(Problem(str(out), None, None, "the output folder exists: give a new --out DIR"))
    total = campaign.size
    progress = _Progress(total) if sys.stderr.isatty() else None
    with interrupts.handled():
        if scheduler == "synchronous":
            records = []
            for index in range(total):
                records.append(campaigns.run_sample(spec_path, index))
                if progress:
                    progress.update(records[-1])
        else:
            records = _on_dask(spec_path, total, scheduler, workers or min(total, available_cores()), progress,
                               connect_timeout)
        records.sort(key=lambda r: r["index"])
        rows = campaigns.summarise(campaign, records)
        campaigns.write_outputs(campaign, records, rows, out, _versions())
    if progress:
        progress.close()
    failed = [r for r in records if r["status"] != "ok"]
    click.echo(f"campaign {campaign.name}: {total} samples of {campaign.procedure_path.name} "
               f"({len(campaign.cells)} cells x {campaign.repeats}), {len(failed)} failed")
    click.echo(campaigns.format_table(campaign, rows))
    for r in failed:
        click.echo(f"FAILED sample {r['index']} (cell {r['cell']}, seed {r['seed']}): {r['message']}", err=True)
    click.echo(f"  samples    {out / 'samples.csv'}")
    click.echo(f"  summary    {out / 'summary.csv'}")
    click.echo(f"             {out / 'campaign.json'}")
    if failed:
        click.echo(f"  rerun one: fcp campaign {spec} --sample {failed[0]['index']}", err=True)
    if len(failed) > campaign.max_failed:
        click.echo(f"{len(failed)} of {total} samples failed (max_failed: {campaign.max_failed})", err=True)
        return EXIT_INVALID_INPUT
    return 0


def _on_dask(spec_path: str, total: int, scheduler: str | None, workers: int, progress,
             connect_timeout: float = 10.0) -> list[dict]:
    import logging

    from distributed import Client, LocalCluster, as_completed

    cluster = None
    if scheduler is None:
        # processes: a sample holds the GIL most of its time (numpy loops, the runner); no
        # dashboard (no port to take), the cluster's own logs only for errors
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
                               silence_logs=logging.ERROR)
        client = Client(cluster)
    else:
        try:
            client = Client(scheduler, timeout=f"{connect_timeout}s")
        except (OSError, TimeoutError, ValueError) as exc:
            raise InvalidInput(Problem("--scheduler", None, None,
                                       f"cannot reach the Dask scheduler at {scheduler}: {exc}")) from None
    futures = []
    try:
        futures = [client.submit(campaigns.run_sample, spec_path, index, key=f"fcp-campaign-{index}-{os.getpid()}", pure=False)
                   for index in range(total)]
        records = []
        for future in as_completed(futures):
            if future.status == "error":
                # run_sample records every failure of its own: this is the worker itself lost
                # (killed, out of memory) or the task not deliverable
                record = campaigns.describe_sample(campaigns.cached_campaign(spec_path)[0], futures.index(future))
                records.append({**record, "status": "failed", "compare": {},
                                "message": f"worker error: {future.exception()!r}"})
            else:
                records.append(future.result())
            if progress:
                progress.update(records[-1])
        return records
    except BaseException:
        if futures:
            client.cancel(futures, force=True)
        if progress:
            progress.close()
        raise
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


class _Progress:
    """``  campaign [######......]  12/40 samples, 1 failed`` on stderr, rewritten in place."""

    def __init__(self, total: int):
        self.total, self.done, self.failed = total, 0, 0
        self._draw()

    def update(self, record: dict) -> None:
        self.done += 1
        self.failed += record["status"] != "ok"
        self._draw()

    def _draw(self) -> None:
        filled = int(30 * self.done / self.total) if self.total else 30
        failed = f", {self.failed} failed" if self.failed else ""
        sys.stderr.write(f"\r  campaign [{'#' * filled}{'.' * (30 - filled)}] {self.done}/{self.total} samples{failed}")
        sys.stderr.flush()

    def close(self) -> None:
        sys.stderr.write("\n")
        sys.stderr.flush()


def _default_out(campaign) -> Path:
    from fcp.language.timebase import utc_now

    stamp = utc_now().replace("-", "").replace(":", "")
    return Path("fcp-campaigns") / f"{campaign.name}-{stamp}"


def _versions() -> dict:
    from importlib.metadata import version

    import numpy

    out = {"numpy": numpy.__version__}
    for name in ("fcp", "scipy", "dask", "distributed"):
        try:
            out[name] = version(name)
        except Exception:  # not installed as a distribution (scipy always is; dask not with synchronous)
            out[name] = None
    return out
