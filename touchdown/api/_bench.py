"""touchdown bench as a function."""

from __future__ import annotations

import os
import platform
from dataclasses import dataclass
from pathlib import Path

from ..exceptions import InputError
from ..files import check_folder_target, write_figure, write_text_atomically
from ..workflows.common.reporting import Reported


@dataclass(frozen=True, repr=False)
class BenchReport(Reported):
    """What :func:`bench` measured: its markdown (``text``, the bench.md it wrote) and the files written."""

    text: str  #: the markdown of bench.md
    files: tuple[Path, ...]  #: the charts and bench.md written

    def report(self) -> str:
        return self.text

    def to_dict(self) -> dict:
        return {"text": self.text, "files": [str(p) for p in self.files]}


def bench(
    out: str | Path = "bench",
    *,
    quick: bool = False,
    seed: int = 0,
    throughput: bool = False,
    trade: bool = False,
    force: bool = False,
) -> BenchReport:
    """Benchmark the forward methods and the inverse fits, speed against accuracy and where each fails: ``touchdown
    bench`` as a function.

    The forward methods are the compiled kernel, a naive closed form, brentq and solve_ivp, each against the mpmath
    oracle; ratios measured in one run are the numbers to compare, since machines are noisy.

    Parameters
    ----------
    out : str or Path, default "bench"
        Folder for the charts and bench.md (created).
    quick : bool, default False
        Small samples (about a minute) instead of the full suite.
    seed : int, default 0
        Seed of the sampled scenes.
    throughput : bool, default False
        Add 10^6 mission-like scenes against solve_ivp and an inversion (minutes).
    trade : bool, default False
        With ``throughput``, add the trade-table and streaming benchmarks.
    force : bool, default False
        Overwrite the files of an earlier run in ``out``.

    Returns
    -------
    BenchReport
        ``text`` (the markdown of bench.md) and ``files`` (the paths written).

    Raises
    ------
    InputError
        ``trade`` without ``throughput``, files of an earlier run in ``out`` without ``force``, or a missing test
        dependency (the suite needs the ``test`` extra: mpmath).

    Examples
    --------
    >>> import touchdown
    >>> report = touchdown.bench("bench", quick=True)  # doctest: +SKIP
    >>> print(report.text)  # doctest: +SKIP
    """
    from ..plots.bench import FIGURES, plot_bench
    from ..workflows.bench.suite import run

    if trade and not throughput:
        raise InputError("`trade` is part of the throughput section: give `throughput` too")
    out = Path(out)
    check_folder_target(out, (*FIGURES, "bench.md"), force)
    try:
        result = run(quick=quick, seed=seed)
    except ModuleNotFoundError as exc:
        raise InputError(f"touchdown bench needs {exc.name} (pip install 'touchdown-regolith[test]')") from None
    out.mkdir(exist_ok=True)
    paths = [write_figure(figure, out / name, force) for name, figure in plot_bench(result).items()]
    machine = f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}"
    text = (
        f"# touchdown bench{' (quick)' if quick else ''}\n\nMeasured in one run on {machine}; ratios are the "
        f"figures to compare.\n\n{result.markdown()}\n\n" + "".join(f"![{p.stem}]({p.name})\n" for p in paths)
    )
    if throughput:
        from ..workflows.bench.throughput import throughput as measure

        text += "\n## Throughput\n\n" + measure(trade=trade) + "\n"
    write_text_atomically(out / "bench.md", text, force)
    return BenchReport(text, (*paths, out / "bench.md"))
