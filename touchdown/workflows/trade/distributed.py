"""Optional Dask backend for trade studies larger than one machine (``pip install 'touchdown-regolith[dask]'``).

:class:`DaskExecutor` has the one method :func:`touchdown.workflows.trade.run_trade` needs, ``submit``: chunks go
to the cluster's workers and are gathered in order, so the table is the one the serial path gives.
"""

from __future__ import annotations

from ...exceptions import InputError

#: Seconds to wait for a scheduler to answer, and for it to have a worker, before giving up with a message.
CONNECT_TIMEOUT = 30.0


class DaskExecutor:
    """A context manager around a dask.distributed client: ``scheduler`` is 'local' (a LocalCluster on this
    machine, ``workers`` processes, or threads with ``processes=False``) or the address of a running scheduler."""

    def __init__(self, scheduler: str = "local", workers: int | None = None, processes: bool = True):
        try:
            from distributed import Client, LocalCluster
        except ImportError:
            raise InputError(
                "the Dask backend needs dask.distributed: pip install 'touchdown-regolith[dask]' (or run without `scheduler`)"
            ) from None
        self._cluster = None
        if scheduler == "local":
            self._cluster = LocalCluster(n_workers=workers, processes=processes, threads_per_worker=1)
            self.client = Client(self._cluster)
        else:
            try:
                self.client = Client(scheduler, timeout=CONNECT_TIMEOUT)
            except (OSError, TimeoutError) as exc:
                raise InputError(
                    f"no Dask scheduler answered at {scheduler} within {CONNECT_TIMEOUT:g} s ({exc})"
                ) from None
            try:
                self.client.wait_for_workers(1, timeout=CONNECT_TIMEOUT)
            except TimeoutError:
                self.client.close()
                raise InputError(
                    f"the Dask scheduler at {scheduler} has no workers after {CONNECT_TIMEOUT:g} s: start some "
                    "(dask worker ADDRESS) or run without `scheduler`"
                ) from None

    def submit(self, function, *args):
        """Run ``function(*args)`` on a worker; returns a future (``.result()``)."""
        return self.client.submit(function, *args, pure=False)

    def shutdown(self) -> None:
        """Close the client (and the local cluster), like :meth:`concurrent.futures.Executor.shutdown`."""
        self.client.close()
        if self._cluster is not None:
            self._cluster.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.shutdown()
