"""Distributed indexing against plain local indexing (docs/scale.md).

    PYTHONPATH=build/src/python /usr/bin/python3 bench/bench_dask.py --bin build/src/cli/topomatch

Prints, for the meshes of --data (default ../shared/data/watertight-train):
  1. `topomatch index` on one thread with both descriptors and with the MRG
     only (models per second per core), and on all cores;
  2. topomatch.distributed.index on a local cluster of 1 and 2 worker
     processes (one thread each, one build thread per task), with both
     descriptors, and the check that each database equals the plain run's;
  3. the driver's commit rate for a synthetic stream of prebuilt results
     (real results with their paths rewritten), and from it how many workers
     building at the measured per-core rate one writer keeps up with;
  4. the mean size of a result and of a database entry.
Quality: every distributed database must equal the local one (all rows but
build_ms); the script says so or fails. Times are wall times on this machine,
shared with other work: treat them as lower bounds of what it can do.
"""

import argparse
import os
import sqlite3
import struct
import subprocess
import sys
import tempfile
import time
import zlib

import topomatch
import topomatch.distributed as td


def rows(db):
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    try:
        out = {}
        for table in ("models", "search_sums", "search_mrg"):
            cur = con.execute(f"SELECT * FROM {table} ORDER BY path")
            keep = [i for i, d in enumerate(cur.description) if d[0] not in ("id", "build_ms")]
            out[table] = [tuple(r[i] for i in keep) for r in cur.fetchall()]
        return out
    finally:
        con.close()


def timed_cli(binary, args):
    start = time.monotonic()
    subprocess.run([binary, *args], check=True, capture_output=True, text=True)
    return time.monotonic() - start


def with_path(result, path):
    """A result (TMIO, db/outcome_io.h) with its path replaced, checksum recomputed."""
    (n,) = struct.unpack_from("<Q", result, 9)
    body = result[:9] + struct.pack("<Q", len(path)) + path + result[17 + n:-4]
    return body + struct.pack("<I", zlib.crc32(body))


def commit_rate(files, count, work):
    prebuilt = [topomatch.build_index_result((f, "", False)) for f in files]
    session = topomatch.IndexSession(os.path.join(work, "commit.db"))
    stream = [with_path(prebuilt[i % len(prebuilt)], f"/synthetic/{i:09d}.off".encode()) for i in range(count)]
    start = time.monotonic()
    for r in stream:
        session.commit(r)
    elapsed = time.monotonic() - start
    assert session.summary()["indexed"] == count
    return count / elapsed, sum(map(len, prebuilt)) / len(prebuilt)


def dask_run(files, workers, db):
    import dask
    import distributed
    with dask.config.set(td.SCHEDULER_CONFIG):
        cluster = distributed.LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                           host="127.0.0.1", dashboard_address=None)
    client = distributed.Client(cluster)
    try:
        client.submit(sum, [1]).result()  # workers up
        start = time.monotonic()
        s = td.index(client, db, files, threads=1)
        elapsed = time.monotonic() - start
    finally:
        client.close()
        cluster.close()
    assert s["failed"] == 0 and s["indexed"] == len(files), s
    return elapsed


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--bin", required=True, help="the topomatch binary")
    p.add_argument("--data", default=os.path.join(here, "..", "..", "shared", "data", "watertight-train"))
    p.add_argument("--limit", type=int, default=0, help="first N files only (0: all)")
    p.add_argument("--commits", type=int, default=2000)
    a = p.parse_args()
    files = topomatch.model_files([a.data])
    if a.limit:
        files = files[:a.limit]
    n = len(files)
    print(f"{n} models of {a.data}; machine: {os.cpu_count()} cores, shared with other work")
    with tempfile.TemporaryDirectory() as work:
        t_both1 = timed_cli(a.bin, ["--threads", "1", "index", *files, "--db", f"{work}/both1.db"])
        t_mrg1 = timed_cli(a.bin, ["--threads", "1", "index", *files, "--db", f"{work}/mrg1.db", "--descriptor", "mrg"])
        t_all = timed_cli(a.bin, ["index", *files, "--db", f"{work}/local.db"])
        print(f"index, 1 thread, mrg + d2: {t_both1:6.1f} s  {n / t_both1:5.2f} models/s/core")
        print(f"index, 1 thread, mrg only: {t_mrg1:6.1f} s  {n / t_mrg1:5.2f} models/s/core")
        print(f"index, {os.cpu_count()} threads, mrg + d2: {t_all:6.1f} s  {n / t_all:5.2f} models/s")
        local = rows(f"{work}/local.db")
        for workers in (1, 2):
            db = f"{work}/dask{workers}.db"
            t = dask_run(files, workers, db)
            same = rows(db) == local
            print(f"dask local:{workers} (1 thread each), mrg + d2: {t:6.1f} s  {n / t:5.2f} models/s  "
                  f"database equal to the local run's: {same}")
            if not same:
                sys.exit("distributed database differs from the local one")
        rate, result_bytes = commit_rate(files[:20], a.commits, work)
        entry = os.path.getsize(f"{work}/local.db") / n
        print(f"driver commits (checked, one transaction each): {rate:7.1f} results/s "
              f"({a.commits} prebuilt results of {result_bytes / 1024:.1f} KiB)")
        print(f"one writer keeps up with {rate / (n / t_both1):.0f} workers building at {n / t_both1:.2f} models/s "
              f"(mrg + d2), {rate / (n / t_mrg1):.0f} at {n / t_mrg1:.2f} models/s (mrg only)")
        print(f"database: {entry / 1024:.1f} KiB per model (file size / models, both descriptors)")


if __name__ == "__main__":
    main()
