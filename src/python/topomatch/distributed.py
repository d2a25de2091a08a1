"""Indexing on a Dask cluster (docs/scale.md).

    from distributed import Client
    import topomatch.distributed
    with Client("tcp://scheduler:8786") as client:
        topomatch.distributed.index(client, "shapes.db", ["/data/meshes"])

The driver (this process) opens the database as its only writer, plans the
files (topomatch.IndexSession: files stored unchanged are skipped, damaged
rows repaired, exactly as a local run), and submits one task per file. A
worker hashes and builds the file (topomatch.build_index_result) in a child
process of its own, under a time and a memory limit, and returns the result
as bytes; the driver checks and commits each result as it arrives, in its own
transaction. A run that stops for any reason leaves committed results
committed: running it again finishes the rest.

With `shards=FOLDER`, each batch of files is written by a worker into its own
database FOLDER/shard-NNNNN.db instead (the batch's position in the sorted
file list; `topomatch db merge` joins them).

From the command line: `topomatch index --dask ADDRESS|local:N PATH... --db FILE`,
which runs `python3 -m topomatch.distributed` with the same options.
"""

import argparse
import json
import os
import pickle
import select
import signal
import struct
import subprocess
import sys
import threading
import time
import uuid
import warnings

import topomatch

# Test-only triggers, read by worker code (never by the library): a file whose
# model name is in TOPOMATCH_TEST_CRASH_ON kills its worker process; one in
# TOPOMATCH_TEST_HANG_ON hangs its build.
CRASH_ON = "TOPOMATCH_TEST_CRASH_ON"
HANG_ON = "TOPOMATCH_TEST_HANG_ON"


# What a scheduler for index runs should be configured with: one task per worker thread,
# none queued on a worker, so that a worker killed by one file's build takes no other
# file's task with it (Dask counts a worker's death against every task it holds).
SCHEDULER_CONFIG = {"distributed.scheduler.worker-saturation": 1.0}


class BuildError(topomatch.Error):
    """A build did not return: its process crashed, hung past the time limit or ran out of memory."""


def parse_size(text):
    """Bytes of '512M', '2G', '1500000' (K, M, G, T: powers of 1024)."""
    if isinstance(text, int):
        return text
    units = {"K": 1 << 10, "M": 1 << 20, "G": 1 << 30, "T": 1 << 40}
    t = str(text).strip().upper().removesuffix("B")
    scale = units.get(t[-1:], 1)
    number = t[:-1] if t[-1:] in units else t
    try:
        value = float(number) * scale
    except ValueError:
        raise topomatch.InputError(f"memory limit: '{text}' is not a size (e.g. 512M, 2G)") from None
    if value < 1 << 20:
        raise topomatch.InputError(f"memory limit: {text} is below 1 MiB")
    return int(value)


def _triggered(variable, path):
    names = os.environ.get(variable, "")
    return bool(names) and os.path.basename(path).split(".")[0] in names.split(",")


# ---------------------------------------------------------------- the build process of a worker thread

def _send(stream, obj):
    data = pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL)
    stream.write(struct.pack("<Q", len(data)) + data)
    stream.flush()


def _receive(stream):
    head = stream.read(8)
    if len(head) < 8:
        return None
    (n,) = struct.unpack("<Q", head)
    data = stream.read(n)
    return pickle.loads(data) if len(data) == n else None


def _serve():
    """The build process: builds the tasks it reads from stdin, one at a time."""
    inp, out = sys.stdin.buffer, sys.stdout.buffer
    sys.stdout = sys.stderr  # nothing but results on the pipe
    while True:
        request = _receive(inp)
        if request is None:
            return
        task, job = request
        if _triggered(HANG_ON, task[0]):
            time.sleep(1e9)
        try:
            result = ("ok", topomatch.build_index_result(task, job["descriptor"], job["d2"], job["threads"],
                                                         job["settings"]))
        except MemoryError:
            result = ("error", f"{task[0]}: out of memory (limit {job['memory_limit']} bytes)")
        except Exception as e:  # noqa: BLE001 (reported to the driver with the file's name)
            result = ("error", f"{task[0]}: {type(e).__name__}: {e}")
        _send(out, result)


class _Builder:
    """A child process that builds models, restarted after a crash or a time-out."""

    def __init__(self, memory_limit):
        self.memory_limit = memory_limit
        package_root = os.path.dirname(os.path.dirname(os.path.abspath(topomatch.__file__)))
        env = dict(os.environ, PYTHONPATH=os.pathsep.join(filter(None, [package_root, os.environ.get("PYTHONPATH")])))

        def limit():
            if memory_limit:
                import resource
                resource.setrlimit(resource.RLIMIT_AS, (memory_limit, memory_limit))

        self.process = subprocess.Popen(
            [sys.executable, "-c", "import topomatch.distributed as d; d._serve()"],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, env=env, preexec_fn=limit)

    def stop(self):
        if self.process.poll() is None:
            self.process.kill()
        self.process.wait()

    def build(self, task, job):
        try:
            _send(self.process.stdin, (task, job))
        except (BrokenPipeError, OSError):
            return self._died(task)
        timeout = job["timeout"]
        ready, _, _ = select.select([self.process.stdout], [], [], timeout if timeout else None)
        if not ready:
            self.stop()
            raise BuildError(f"{task[0]}: no result after the time limit of {timeout:g} s (build stopped)")
        answer = _receive(self.process.stdout)
        if answer is None:
            return self._died(task)
        kind, value = answer
        if kind == "error":
            raise BuildError(value)
        return value

    def _died(self, task):
        code = self.process.wait()
        how = f"signal {-code}" if code < 0 else f"exit code {code}"
        if code == -signal.SIGKILL and self.memory_limit:
            how += f", maybe its memory limit of {self.memory_limit} bytes"
        raise BuildError(f"{task[0]}: the build process died ({how})")


_local = threading.local()


def _builder(memory_limit):
    b = getattr(_local, "builder", None)
    if b is None or b.process.poll() is not None or b.memory_limit != memory_limit:
        if b is not None:
            b.stop()
        b = _local.builder = _Builder(memory_limit)
    return b


def _build_one(task, job):
    if job["isolate"]:
        b = _builder(job["memory_limit"])
        try:
            return b.build(task, job)
        except BuildError:
            b.stop()
            raise
    return topomatch.build_index_result(task, job["descriptor"], job["d2"], job["threads"], job["settings"])


def build_task(task, job):
    """A worker's task: the result bytes of one file (topomatch.build_index_result)."""
    if _triggered(CRASH_ON, task[0]):
        os.kill(os.getpid(), signal.SIGKILL)
    return _build_one(task, job)


def shard_task(shard, files, job, tries):
    """A worker's task: indexes `files` into the database `shard`, each file
    built as build_task does and tried up to `tries` times before it is
    recorded as failed in the shard. Returns the shard's summary."""
    session = topomatch.IndexSession(shard, job["descriptor"], job["rebuild"], job["d2"], job["settings"])
    for task in session.plan(files):
        if _triggered(CRASH_ON, task[0]):
            os.kill(os.getpid(), signal.SIGKILL)
        for attempt in range(tries):
            try:
                session.commit(_build_one(task, job))
                break
            except BuildError as e:
                if attempt + 1 == tries:
                    session.commit_failure(task[0], f"{e} ({tries} tries)")
    return session.summary()


# ---------------------------------------------------------------- the driver

class _Progress:
    """'index done/total  rate/s  Ns left' on stderr, as the command line prints it."""

    def __init__(self, enabled, total):
        self.enabled, self.total = enabled, total
        self.start = self.last = time.monotonic()

    def update(self, done):
        if not self.enabled:
            return
        now = time.monotonic()
        if done < self.total and now - self.last < 0.2:
            return
        self.last = now
        rate = done / (now - self.start) if now > self.start else 0
        left = (self.total - done) / rate if rate > 0 else 0
        sys.stderr.write(f"\rindex {done}/{self.total}  {rate:.1f}/s  {left:.0f}s left   ")
        sys.stderr.flush()

    def finish(self):
        if self.enabled:
            self.update(self.total)
            sys.stderr.write("\n")


def _job(descriptor, rebuild, d2, threads, timeout, memory_limit, isolate, options, settings):
    merged = dict(options or {})
    merged.update(settings)
    return {"descriptor": descriptor, "rebuild": rebuild, "d2": d2, "threads": threads,
            "timeout": timeout, "memory_limit": parse_size(memory_limit) if memory_limit else None,
            "isolate": isolate or bool(timeout) or bool(memory_limit), "settings": merged}


def _failure_message(path, error, retries):
    """The error recorded for a file whose task failed every try; raises for a
    failure that is the cluster's, not the file's (e.g. workers that cannot
    import topomatch), which stops the run instead of failing every file."""
    from distributed.scheduler import KilledWorker
    if isinstance(error, KilledWorker):
        return f"{path}: its worker process died each time it built it (KilledWorker after the allowed failures)"
    if isinstance(error, BuildError):
        return f"{error} ({retries + 1} tries)"
    raise topomatch.Error(f"a worker could not run the task of {path} ({type(error).__name__}: {error}); "
                          "is the same topomatch installed for the workers' Python?") from error


def _run(client, items, submit, on_result, on_error, window):
    """Submits items at most `window` at a time, handing each finished one
    to on_result(item, value) or on_error(item, exception) as it arrives."""
    from distributed import as_completed
    from concurrent.futures import CancelledError
    pending = iter(items)
    owner = {}
    done = as_completed()
    for item in pending:
        f = submit(item)
        owner[f.key] = item
        done.add(f)
        if len(owner) >= window:
            break
    for f in done:
        item = owner.pop(f.key)
        if f.status == "cancelled":
            raise CancelledError(f"lost the task of {item!r}")  # the scheduler went away
        if f.status == "error":
            on_error(item, f.exception())
        else:
            on_result(item, f.result())
        f.release()
        nxt = next(pending, None)
        if nxt is not None:
            g = submit(nxt)
            owner[g.key] = nxt
            done.add(g)


def index(client, db, paths, descriptor="both", rebuild=False, options=None, *, d2=None, retries=2, timeout=None,
          memory_limit=None, threads=1, isolate=True, shards=None, batch_size=64, window=None, progress=False,
          **settings):
    """Indexes the mesh files among `paths` (folders searched recursively) on
    the cluster of `client` (a distributed.Client) into the database `db`.

    descriptor, rebuild, options and the settings keywords are index()'s; d2
    a dict of D2 options (pairs, bins, seed). Each file is tried at most
    retries + 1 times (a task that raised; a worker that died is counted by the
    scheduler's distributed.scheduler.allowed-failures) and then recorded as
    failed. timeout (s) and memory_limit (bytes or '2G') bound one build, run
    in a child process of the worker (isolate); threads: threads per build.
    shards: a folder; each batch of batch_size files is written by a worker
    into FOLDER/shard-NNNNN.db and `db` is not written. window: tasks in
    flight (default 4 per worker thread). Returns index()'s summary dict.
    """
    job = _job(descriptor, rebuild, d2, threads, timeout, memory_limit, isolate, options, settings)
    if window is None:
        window = max(8, 4 * sum(client.nthreads().values()))
    token = uuid.uuid4().hex[:12]
    if shards is not None:
        return _index_shards(client, db, paths, job, retries, shards, batch_size, window, progress, token)
    session = topomatch.IndexSession(db, descriptor, rebuild, d2, job["settings"])
    tasks = session.plan(paths)
    bar = _Progress(progress, len(tasks))
    finished = [0]

    def submit(i):
        return client.submit(build_task, tasks[i], job, key=f"topomatch-build-{token}-{i}", retries=retries,
                             pure=False)

    def count():
        finished[0] += 1
        bar.update(finished[0])

    def on_result(i, data):
        session.commit(data)
        count()

    def on_error(i, error):
        session.commit_failure(tasks[i][0], _failure_message(tasks[i][0], error, retries))
        count()

    _run(client, range(len(tasks)), submit, on_result, on_error, window)
    bar.finish()
    return session.summary()


def shard_name(batch):
    """The file name of batch `batch`'s shard."""
    return f"shard-{batch:05d}.db"


def _index_shards(client, db, paths, job, retries, folder, batch_size, window, progress, token):
    files = topomatch.model_files(paths)
    os.makedirs(folder, exist_ok=True)
    folder = os.path.abspath(folder)
    batches = [files[i:i + batch_size] for i in range(0, len(files), batch_size)]
    bar = _Progress(progress, len(files))
    total = {"total": len(files), "indexed": 0, "skipped": 0, "failed": 0, "repaired": 0, "failures": [],
             "shards": [os.path.join(folder, shard_name(b)) for b in range(len(batches))]}
    finished = [0]

    def submit(b):
        return client.submit(shard_task, os.path.join(folder, shard_name(b)), batches[b], job, retries + 1,
                             key=f"topomatch-shard-{token}-{b}", retries=retries, pure=False)

    def on_result(b, summary):
        for k in ("indexed", "skipped", "failed", "repaired"):
            total[k] += summary[k]
        total["failures"] += summary["failures"]
        finished[0] += len(batches[b])
        bar.update(finished[0])

    def on_error(b, error):
        # The batch's worker died every time: its files not yet in the shard are left for a rerun.
        message = _failure_message(shard_name(b), error, retries)
        for f in batches[b]:
            total["failures"].append((f, f"{message}; in batch {b} ({shard_name(b)})"))
        total["failed"] += len(batches[b])
        finished[0] += len(batches[b])
        bar.update(finished[0])

    _run(client, range(len(batches)), submit, on_result, on_error, window)
    bar.finish()
    total["failures"].sort()
    return total


# ---------------------------------------------------------------- the command line

def _client(address, workers, retries):
    """A Client of the scheduler at `address`, or of a local cluster for 'local:N'."""
    import dask
    from distributed import Client, LocalCluster
    if address.startswith("local:"):
        try:
            n = int(address[len("local:"):])
        except ValueError:
            n = 0
        if n < 1:
            raise topomatch.InputError(f"--dask {address}: expected local:N with N >= 1 workers")
        dask.config.set(SCHEDULER_CONFIG | {"distributed.scheduler.allowed-failures": retries})
        with warnings.catch_warnings():  # "Port 8787 is already in use": another local cluster's; any port will do
            warnings.filterwarnings("ignore", message="Port .* is already in use")
            cluster = LocalCluster(n_workers=n, threads_per_worker=workers, processes=True, host="127.0.0.1",
                                   dashboard_address=None)
        return Client(cluster), cluster
    return Client(address, timeout=30), None


def main(argv=None):
    p = argparse.ArgumentParser(prog="python3 -m topomatch.distributed",
                                description="topomatch index on a Dask cluster (topomatch index --dask).")
    p.add_argument("paths", nargs="+")
    p.add_argument("--dask", required=True, help="scheduler address (tcp://HOST:PORT) or local:N")
    p.add_argument("--db", default="topomatch.db")
    p.add_argument("--descriptor", default="both", choices=["mrg", "d2", "both"])
    p.add_argument("--rebuild", action="store_true")
    p.add_argument("--settings", default="{}", help="settings as JSON (names of topomatch.setting_names())")
    p.add_argument("--d2", default="null", help="D2 options as JSON {pairs, bins, seed}")
    p.add_argument("--retries", type=int, default=2)
    p.add_argument("--timeout", type=float, default=0, help="seconds per build, 0: none")
    p.add_argument("--memory-limit", default=None, help="bytes per build (K, M, G suffixes)")
    p.add_argument("--threads", type=int, default=1, help="threads per build")
    p.add_argument("--worker-threads", type=int, default=1, help="threads of each local:N worker")
    p.add_argument("--shards", default=None, help="write one shard database per batch into this folder")
    p.add_argument("--batch-size", type=int, default=64)
    p.add_argument("--progress", action="store_true")
    a = p.parse_args(argv)
    start = time.monotonic()
    try:
        import distributed  # noqa: F401
    except ImportError:
        sys.stderr.write("topomatch: --dask needs Dask's distributed package for "
                         f"{sys.executable} (Debian: apt-get install python3-distributed)\n")
        return 4
    try:
        client, cluster = _client(a.dask, a.worker_threads, a.retries)
    except topomatch.Error as e:
        sys.stderr.write(f"topomatch: {e}\n")
        return 2
    except OSError as e:
        sys.stderr.write(f"topomatch: cannot reach the Dask scheduler {a.dask}: {e}\n")
        return 4
    try:
        s = index(client, a.db, a.paths, a.descriptor, a.rebuild, json.loads(a.settings), d2=json.loads(a.d2),
                  retries=a.retries, timeout=a.timeout or None, memory_limit=a.memory_limit, threads=a.threads,
                  shards=a.shards, batch_size=a.batch_size, progress=a.progress or sys.stderr.isatty())
    except topomatch.InputError as e:
        sys.stderr.write(f"topomatch: {e}\n")
        return 3
    except topomatch.DatabaseError as e:
        sys.stderr.write(f"topomatch: {e}\n")
        return 4
    except Exception as e:  # noqa: BLE001 (the scheduler or a worker went away: what is committed stays)
        sys.stderr.write(f"topomatch: the distributed run stopped ({type(e).__name__}: {e}); what was committed "
                         "is kept: run the same command again to finish\n")
        return 4
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    for path, error in s["failures"]:
        sys.stderr.write(f"topomatch: failed: {error}\n")
    repaired = f" ({s['repaired']} with damaged stored descriptors, rebuilt)" if s["repaired"] else ""
    target = a.db if a.shards is None else f"{a.shards} ({len(s['shards'])} shards)"
    print(f"{target}: indexed {s['indexed']}{repaired}, skipped {s['skipped']}, failed {s['failed']} of "
          f"{s['total']} files in {time.monotonic() - start:.1f} s", flush=True)
    return 1 if s["failed"] else 0


if __name__ == "__main__":
    # Run as python3 -m: the tasks must be those of the module topomatch.distributed (the
    # workers import it), not of __main__ (which would be pickled by value).
    from topomatch.distributed import main as module_main
    sys.exit(module_main())
