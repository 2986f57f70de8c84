"""Speed of the exact kernel against drawing the forces alone and the Euler reference.

Run ``python -m stickslip.benchmark`` (``--help`` for options). Everything runs
on one core in one process; each rate is the best of ``--repeat`` timings, so
that a busy machine's noise shows as spread, not as a lower figure.

``--plan`` times instead ``snakemake -n`` of synthetic scans of 10^3 and 10^4
points, and ``--job`` the start of a point job (process start to first
interval), in a copy of the workflow of ``--workflow``
(:mod:`stickslip.workflow_benchmark`).

Goals (issue "Simulation core"): the exact kernel at >= 20 million intervals
per second; a whole simulation (drawing + kernel) at >= 50 % of the rate of
drawing the forces alone; the kernel >= 30 times the Euler reference at
dt = 1e-3. Issue 11: 10^4 points planned in <= 20 s; <= 0.5 s from the start
of a point job to its first interval.
"""

from __future__ import annotations

import argparse
import time

import numpy as np


def _best_rate(work, n_intervals, repeat):
    best = np.inf
    for _ in range(repeat):
        start = time.perf_counter()
        work()
        best = min(best, time.perf_counter() - start)
    return n_intervals / best


def measure(
    n_intervals: int = 20_000_000,
    euler_intervals: int = 20_000,
    T: float = 0.5,
    mu: float = 0.6438,
    repeat: int = 3,
    spec: dict | None = None,
) -> dict:
    """Intervals per second of each way of running the model, measured in this process."""
    # Imported here, not at the top, so that `stickslip --help` (whose parser
    # takes this module's options) does not wait for numba.
    from . import dynamics
    from .forces import DEFAULT_SPEC, make_distribution
    from .simulation import _force_batches, draw_nodes, replica_generator, run_replica

    distribution = make_distribution(spec or DEFAULT_SPEC)
    T_values = np.array([T])
    nodes = draw_nodes(replica_generator(0, distribution, 0), distribution, n_intervals)

    def forces_alone():
        for _ in _force_batches(replica_generator(0, distribution, 0), distribution, n_intervals):
            pass

    def kernel_alone():
        dynamics.advance(nodes, T_values, mu, 1.0, False, 0, np.zeros(1), np.zeros((1, dynamics.N_ACC)))

    def simulation():
        run_replica(T_values, mu, distribution, n_intervals, 0, seed=0, replica=0)

    def euler():
        dynamics.euler_reference(nodes[: euler_intervals + 1], T, mu, 1.0, False, 0, 1e-3)

    # compile (or load from numba's cache) before timing
    dynamics.advance(nodes[:10], T_values, mu, 1.0, False, 0, np.zeros(1), np.zeros((1, dynamics.N_ACC)))
    dynamics.euler_reference(nodes[:10], T, mu, 1.0, False, 0, 1e-3)
    rates = {
        "forces alone": _best_rate(forces_alone, n_intervals, repeat),
        "exact kernel alone": _best_rate(kernel_alone, n_intervals, repeat),
        "simulation (forces + kernel)": _best_rate(simulation, n_intervals, repeat),
        "Euler reference, dt = 1e-3": _best_rate(euler, euler_intervals, repeat),
    }
    return rates


def positive_int(text: str) -> int:
    """An integer >= 1, for argparse (which names the option in the error); the CLI uses it too."""
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be an integer >= 1, got {text!r}")
    return value


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The benchmark's options, shared by ``python -m stickslip.benchmark`` and ``stickslip benchmark``."""
    parser.add_argument("--intervals", type=positive_int, default=20_000_000, help="intervals per timing (default 2e7)")
    parser.add_argument(
        "--euler-intervals", type=positive_int, default=20_000, help="intervals for the Euler reference (default 2e4)"
    )
    parser.add_argument("--T", type=float, default=0.5, help="T' of the run (default 0.5)")
    parser.add_argument(
        "--repeat", type=positive_int, default=3, help="timings per figure; the best is kept (default 3)"
    )
    parser.add_argument(
        "--plan",
        type=positive_int,
        nargs="*",
        metavar="POINTS",
        help="instead, time snakemake -n of synthetic scans of POINTS points (default 1000 10000)",
    )
    parser.add_argument(
        "--job",
        action="store_true",
        help="instead, time a point job from process start to first interval (--repeat runs)",
    )
    parser.add_argument(
        "--workflow",
        default=".",
        metavar="DIR",
        help="the workflow folder for --plan and --job (default: the current directory)",
    )


def run(args: argparse.Namespace) -> None:
    """Measure with the options of :func:`add_arguments` and print the rates and ratios."""
    if args.plan is not None or args.job:
        from . import workflow_benchmark

        if args.plan is not None:
            workflow_benchmark.run_plan(args.workflow, args.plan or [1_000, 10_000])
        if args.job:
            workflow_benchmark.run_job(args.workflow, args.repeat)
        return
    rates = measure(args.intervals, args.euler_intervals, args.T, repeat=args.repeat)
    print(f"stickslip benchmark: default force distribution, T' = {args.T}, one core, best of {args.repeat}")
    for name, rate in rates.items():
        print(f"  {name:<32s} {rate / 1e6:10.3f} million intervals/s")
    kernel = rates["exact kernel alone"]
    print("ratios:")
    print(f"  exact kernel alone                 {kernel / 1e6:8.1f} M/s      (goal >= 20 M/s)")
    print(
        f"  simulation / forces alone          {rates['simulation (forces + kernel)'] / rates['forces alone']:8.2f}          (goal >= 0.50)"
    )
    print(
        f"  exact kernel / Euler (dt = 1e-3)   {kernel / rates['Euler reference, dt = 1e-3']:8.0f} x        (goal >= 30 x)"
    )


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    add_arguments(parser)
    run(parser.parse_args(argv))


if __name__ == "__main__":
    main()
