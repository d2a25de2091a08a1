"""topomatch.distributed against a plain local index run, on one local Dask
cluster of 2 worker processes (127.0.0.1 only), shut down at the end."""

import contextlib
import os
import shutil
import signal
import sqlite3
import subprocess
import threading
import time

import pytest

import topomatch

distributed = pytest.importorskip("distributed")
import dask  # noqa: E402 (after the skip: dask comes with distributed)

import topomatch.distributed as td  # noqa: E402

# The options of every run here: a quicker MRG and D2, the default preset otherwise.
FAST = {"rnum": 5, "d2": {"pairs": 1 << 14}}
FAST_FLAGS = ["--rnum", "5", "--d2-pairs", str(1 << 14)]


def rows(db):
    """Every row of the database's tables, without the times (build_ms, indexed_at) and row ids, in path order."""
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    try:
        out = {}
        for table in ("models", "search_sums", "search_mrg"):
            cur = con.execute(f"SELECT * FROM {table} ORDER BY path")
            keep = [i for i, d in enumerate(cur.description) if d[0] not in ("id", "build_ms", "indexed_at")]
            out[table] = [tuple(r[i] for i in keep) for r in cur.fetchall()]
        out["params"] = con.execute("SELECT value FROM meta WHERE key = 'params'").fetchone()
        return out
    finally:
        con.close()


@pytest.fixture(scope="module")
def cluster():
    """Two worker processes of one thread; a worker that dies while building
    a file twice (allowed-failures 1) gives KilledWorker. The test-only
    triggers are set before the workers start, so restarted ones keep them."""
    os.environ[td.CRASH_ON] = "crash_here"
    os.environ[td.HANG_ON] = "hang_here"
    with dask.config.set(td.SCHEDULER_CONFIG | {"distributed.scheduler.allowed-failures": 1}):
        cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                           dashboard_address=None)
        client = distributed.Client(cluster)
        try:
            yield client
        finally:
            client.close()
            cluster.close()
            del os.environ[td.CRASH_ON], os.environ[td.HANG_ON]


@pytest.fixture(scope="module")
def local_run(collection, tmp_path_factory):
    """The collection indexed by a plain local run (the command line's)."""
    binary = os.environ.get("TOPOMATCH_BIN")
    if not binary:
        pytest.skip("TOPOMATCH_BIN is not set (run through ctest)")
    db = tmp_path_factory.mktemp("local") / "local.db"
    done = subprocess.run([binary, "index", collection, "--db", db, *FAST_FLAGS], capture_output=True, text=True)
    assert done.returncode == 0 and "indexed 16, skipped 0, failed 0 of 16" in done.stdout, done.stderr
    return rows(db)


def test_two_workers_give_the_local_database_and_rerun_skips(cli, cluster, collection, local_run, tmp_path):
    db = tmp_path / "dask.db"
    s = td.index(cluster, db, [collection], **FAST)
    assert (s["total"], s["indexed"], s["skipped"], s["failed"]) == (16, 16, 0, 0)
    assert rows(db) == local_run
    again = td.index(cluster, db, [collection], **FAST)
    assert (again["indexed"], again["skipped"]) == (0, 16)
    assert rows(db) == local_run
    # A local run over the distributed database skips every file too: the same rules.
    assert "skipped 16" in cli("index", collection, "--db", db, *FAST_FLAGS).stdout


@contextlib.contextmanager
def two_workers():
    """A cluster of its own for a test that kills workers: Dask 2022.12 may shut down a
    restarted worker that was asked for a result its predecessor held, so such a
    cluster is not reused."""
    with dask.config.set(td.SCHEDULER_CONFIG):
        cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                           dashboard_address=None)
    client = distributed.Client(cluster)
    try:
        yield client
    finally:
        client.close()
        cluster.close()


def test_a_killed_worker_loses_nothing_and_commits_nothing_twice(collection, local_run, tmp_path):
    with two_workers() as cluster:
        killed_run(cluster, collection, local_run, tmp_path)


def killed_run(cluster, collection, local_run, tmp_path):
    db = tmp_path / "killed.db"
    killed = []

    def kill_one_busy_worker():
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline and not killed:
            busy = [w for w, keys in cluster.processing().items() if keys]
            committed = os.path.exists(db) and rows_committed(db) >= 2
            if busy and committed:
                pid = cluster.run(os.getpid, workers=[busy[0]])[busy[0]]
                os.kill(pid, signal.SIGKILL)
                killed.append(pid)
            time.sleep(0.02)

    killer = threading.Thread(target=kill_one_busy_worker)
    killer.start()
    try:
        s = td.index(cluster, db, [collection], **FAST)
    finally:
        killer.join()
    assert killed, "no worker was killed mid-run"
    # Each file committed exactly once: 16 commits of 16 files, none failed or skipped.
    assert (s["total"], s["indexed"], s["skipped"], s["failed"]) == (16, 16, 0, 0)
    assert rows(db) == local_run


def rows_committed(db):
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    try:
        return con.execute("SELECT count(*) FROM models").fetchone()[0]
    except sqlite3.Error:
        return 0
    finally:
        con.close()


def few_files(collection, folder, bad_name):
    """Three files of the collection and a copy of one named `bad_name`."""
    folder.mkdir()
    files = sorted(p for p in collection.iterdir() if p.suffix == ".off")[:3]
    for f in files:
        shutil.copy(f, folder / f.name)
    shutil.copy(files[0], folder / f"{bad_name}.off")
    return folder


def stored_status(db):
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    try:
        return con.execute("SELECT name, status, error FROM models").fetchall()
    finally:
        con.close()


def test_a_hanging_file_hits_the_time_limit(cluster, collection, tmp_path):
    folder = few_files(collection, tmp_path / "in", "hang_here")
    db = tmp_path / "hang.db"
    start = time.monotonic()
    s = td.index(cluster, db, [folder], retries=1, timeout=1.5, **FAST)
    assert time.monotonic() - start < 30
    assert (s["total"], s["indexed"], s["failed"]) == (4, 3, 1)
    [(path, error)] = s["failures"]
    assert path.endswith("hang_here.off") and "time limit of 1.5 s" in error and "2 tries" in error


def test_shards_hold_the_rows_of_one_run(cluster, collection, local_run, tmp_path):
    folder = tmp_path / "shards"
    s = td.index(cluster, None, [collection], shards=folder, batch_size=5, **FAST)
    assert (s["total"], s["indexed"], s["failed"]) == (16, 16, 0)
    names = sorted(os.listdir(folder))
    assert [n for n in names if n.endswith(".db")] == [td.shard_name(b) for b in range(4)]
    union = {"models": [], "search_sums": [], "search_mrg": []}
    for name in names:
        if name.endswith(".db"):
            part = rows(folder / name)
            assert part["params"] == local_run["params"]
            for table in union:
                union[table] += part[table]
    for table in union:
        assert sorted(union[table]) == local_run[table]
    again = td.index(cluster, None, [collection], shards=folder, batch_size=5, **FAST)
    assert (again["indexed"], again["skipped"]) == (0, 16)


def test_results_are_checked_before_they_are_committed(collection, tmp_path):
    files = topomatch.model_files([collection])
    good = topomatch.build_index_result((files[0], "", False), rnum=5)
    other = topomatch.build_index_result((files[0], "", False), rnum=4)
    session = topomatch.IndexSession(tmp_path / "checked.db", rnum=5)
    damaged = bytearray(good)
    damaged[len(damaged) // 2] ^= 1
    for bad, reason in ((b"nonsense", "not an index result"), (bytes(damaged), "checksum"),
                        (other, "other parameters"), (good[:-9], "checksum")):
        with pytest.raises(topomatch.InputError, match=reason):
            session.commit(bad)
    assert session.summary()["indexed"] == 0 and rows_committed(tmp_path / "checked.db") == 0
    assert session.commit(good)["status"] == "indexed"


def test_the_command_line_runs_the_driver_on_a_scheduler(cli, cluster, collection, tmp_path):
    folder = few_files(collection, tmp_path / "in", "extra")
    db = tmp_path / "cli.db"
    address = cluster.scheduler.address
    done = cli("index", "--dask", address, folder, "--db", db, "--rnum", "5", "--descriptor", "mrg")
    assert "indexed 4, skipped 0, failed 0 of 4 files" in done.stdout
    local = tmp_path / "local.db"
    cli("index", folder, "--db", local, "--rnum", "5", "--descriptor", "mrg")
    assert rows(db) == rows(local)
    again = cli("index", "--dask", address, folder, "--db", db, "--rnum", "5", "--descriptor", "mrg")
    assert "indexed 0, skipped 4, failed 0 of 4 files" in again.stdout
    bad = cli("index", "--dask", "local:0", folder, "--db", db, check=False)
    assert bad.returncode == 2 and "local:N" in bad.stderr


def test_a_file_that_kills_its_worker_is_recorded_failed(cli, cluster, collection, tmp_path):
    # Through the command line's local cluster (allowed-failures = --retries): the trigger
    # (set by the cluster fixture) reaches its workers through the environment.
    folder = few_files(collection, tmp_path / "in", "crash_here")
    db = tmp_path / "crash.db"
    done = cli("index", "--dask", "local:2", "--retries", "1", folder, "--db", db, *FAST_FLAGS, check=False)
    assert done.returncode == 1, done.stderr
    assert "indexed 3, skipped 0, failed 1 of 4 files" in done.stdout
    assert "topomatch: failed: " in done.stderr and "crash_here.off: its worker process died" in done.stderr
    status = {name: state for name, state, _ in stored_status(db)}
    assert status.pop("crash_here") == "failed" and set(status.values()) == {"ok"} and len(status) == 3
