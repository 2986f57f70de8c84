"""Speed of the exact kernel against drawing the forces alone and the Euler reference.

Run ``python -m stickslip.benchmarks`` (``--help`` for options). Everything runs
on one core in one process; each rate is the best of ``--repeat`` timings, so
that a busy machine's noise shows as spread, not as a lower figure.

Each force stream version (:data:`stickslip.forces.distributions.STREAMS`) is timed: the
forces alone (the batches a replica draws) and a whole simulation (drawing +
kernel), beside the exact kernel alone and the *stream limit*, the rate at
which numpy's PCG64 fills a preallocated buffer with ``random()`` (the
uniforms the table sampler of stream 2 consumes, about one per force). The
kernel and the simulation run one replica and :data:`stickslip.simulation.replicas.LANES`
side by side, as a batch runs a point; the rates count intervals of every
replica.
``--families`` times the forces of every family and truncation instead,
``--flows`` the flows (:mod:`stickslip.benchmarks.flows`).

``--plan`` times instead ``snakemake -n`` of synthetic scans of 10^3 and 10^4
points, ``--replan`` the same of such a scan simulated, ``--pipeline`` the
default call and the paper's run from an empty ``results/``, and ``--job``
the start of a batch job (process start to first interval), in a copy of
the workflow of ``--workflow``
(:mod:`stickslip.benchmarks.pipeline`).

The targets the package is developed against (the ``goal`` columns of the
output): the exact kernel at >= 20 million intervals per second; a whole
simulation (drawing + kernel) at >= 50 % of the rate of drawing the forces
alone; the kernel >= 30 times the Euler reference at dt = 1e-3; stream 2's
forces at >= 80 M/s for the default distribution and >= 50 M/s for every
family and truncation; a whole simulation at >= 40 M intervals/s.

What it tells you: how fast this machine simulates, beside the rates that
the cost estimates of the pipeline and of `stickslip simulate` assume
(stickslip.workflow.planning; they decide what --max-cpu-hours refuses). Well below
them, expect runs to take longer than their plan says. The ratios say where
the time goes: drawing the forces, or integrating the motion.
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
    """Intervals per second of each way of running the model, measured in this process.

    Returns
    -------
    dict
        Name -> rate (intervals, or uniforms for the stream limit, per second).
    """
    # Imported here, not at the top, so that `stickslip --help` (whose parser
    # takes this module's options) does not wait for numba.
    from ..forces.distributions import DEFAULT_SPEC, STREAMS, make_distribution
    from ..model import dynamics
    from ..simulation.replicas import (
        CHUNK_INTERVALS,
        LANES,
        draw_nodes,
        force_batches,
        replica_generator,
        run_replicas,
    )

    distribution = make_distribution(spec or DEFAULT_SPEC)
    T_values = np.array([T])
    # The side-by-side cases run LANES replicas of n_intervals / LANES each: the same work in all.
    per_lane = max(1, n_intervals // LANES)
    nodes = draw_nodes(replica_generator(0, distribution, 0), distribution, n_intervals)
    lane_nodes = np.stack(
        [draw_nodes(replica_generator(0, distribution, r), distribution, per_lane) for r in range(LANES)]
    )
    buffer = np.empty(CHUNK_INTERVALS)
    uniforms = np.random.Generator(np.random.PCG64(0))

    # At least one buffer, so that a short run (--intervals 2000) still measures it.
    buffers = max(1, n_intervals // CHUNK_INTERVALS)

    def stream_limit():
        for _ in range(buffers):
            uniforms.random(out=buffer)

    def forces_alone(stream):
        for _ in force_batches(replica_generator(0, distribution, 0, stream), distribution, n_intervals, stream):
            pass

    def kernel_alone(lanes):
        these = nodes.reshape(1, -1) if lanes == 1 else lane_nodes
        dynamics.advance(these, T_values, mu, 1.0, False, 0, np.zeros((lanes, 1)), np.zeros((lanes, 1, dynamics.N_ACC)))

    def simulation(stream, lanes):
        run_replicas(T_values, mu, distribution, n_intervals // lanes, 0, 0, range(lanes), stream=stream)

    def euler():
        dynamics.euler_reference(nodes[: euler_intervals + 1], T, mu, 1.0, False, 0, 1e-3)

    # compile (or load from numba's cache), and build stream 2's tables, before timing
    kernel_alone(1)
    dynamics.euler_reference(nodes[:10], T, mu, 1.0, False, 0, 1e-3)
    for stream in STREAMS:
        distribution.sample(np.random.default_rng(0), 10, stream)
    rates = {"stream limit (PCG64 random() into a buffer)": _best_rate(stream_limit, buffers * CHUNK_INTERVALS, repeat)}
    for stream in STREAMS:
        rates[f"forces alone, stream {stream}"] = _best_rate(lambda s=stream: forces_alone(s), n_intervals, repeat)
    rates["exact kernel alone, 1 replica"] = _best_rate(lambda: kernel_alone(1), n_intervals, repeat)
    rates[f"exact kernel alone, {LANES} replicas side by side"] = _best_rate(
        lambda: kernel_alone(LANES), per_lane * LANES, repeat
    )
    rates["simulation (forces + kernel), stream 2, 1 replica"] = _best_rate(
        lambda: simulation(2, 1), n_intervals, repeat
    )
    for stream in STREAMS:
        rates[f"simulation (forces + kernel), stream {stream}, {LANES} replicas"] = _best_rate(
            lambda s=stream: simulation(s, LANES), per_lane * LANES, repeat
        )
    rates["Euler reference, dt = 1e-3"] = _best_rate(euler, euler_intervals, repeat)
    return rates


def family_cases() -> dict[str, dict]:
    """A spec of every family (its defaults; the shipped data file for the empirical one) and truncations of each.

    Truncations: below at 0.2, above at 3, both, and (exponential) the far
    tail above 20, where F(f_min) = 1 - 2e-9.
    """
    from pathlib import Path

    from ..forces.families import FAMILIES

    data = Path(__file__).resolve().parents[3] / "config/data/mueth-samples.txt"
    cases = {}
    for name, cls in FAMILIES.items():
        if cls.point_mass is not None:
            continue  # no randomness to time
        if cls.reads_data:
            if not data.is_file():
                continue
            base = {"family": name, "file": str(data)}
        else:
            base = {"family": name}
        cases[name] = base
        for truncate in ([0.2, None], [None, 3.0], [0.2, 3.0]):
            cases[f"{name} {truncate}"] = base | {"truncate": truncate}
    cases["gamma k=0.7"] = {"family": "gamma", "k": 0.7}
    cases["exponential [20, None]"] = {"family": "exponential", "truncate": [20.0, None]}
    return cases


def measure_families(n_forces: int = 4_000_000, repeat: int = 3) -> dict:
    """Forces per second of each stream for every case of :func:`family_cases`: name -> {stream: rate}."""
    from ..forces.distributions import STREAMS, make_distribution
    from ..simulation.replicas import force_batches, replica_generator

    rates = {}
    for name, spec in family_cases().items():
        distribution = make_distribution(spec)
        rates[name] = {}
        for stream in STREAMS:
            distribution.sample(np.random.default_rng(0), 10, stream)

            def forces(stream=stream, distribution=distribution):
                rng = replica_generator(0, distribution, 0, stream)
                for _ in force_batches(rng, distribution, n_forces, stream):
                    pass

            rates[name][stream] = _best_rate(forces, n_forces, repeat)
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
    """The benchmark's options, shared by ``python -m stickslip.benchmarks`` and ``stickslip benchmark``."""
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
        "--replan",
        type=positive_int,
        nargs="*",
        metavar="POINTS",
        help="instead, simulate the dataset of a synthetic scan of POINTS points, then time snakemake -n of it "
        "up to date (default 10000)",
    )
    parser.add_argument(
        "--pipeline",
        nargs="*",
        choices=["default", "paper"],
        metavar="CALL",
        help="instead, run the workflow from an empty results/ in a copy and time it: default (the paper's run and "
        "the reconciliation) or paper (its run alone); default both",
    )
    parser.add_argument(
        "--scan",
        type=positive_int,
        nargs="+",
        metavar="POINTS",
        help="instead, run a scan of POINTS points (seeds x 100 T', 8 replicas x 1e5 intervals, every product) "
        "from an empty results/ in a copy, and print each stage's wall and CPU seconds and the whole's ratio to "
        "the simulation's CPU over the cores",
    )
    parser.add_argument(
        "--cores", type=positive_int, default=None, help="cores for --scan (default: all of this machine's)"
    )
    parser.add_argument(
        "--record",
        default=None,
        metavar="JSON",
        help="with --scan, also write the figures to JSON, their plot beside it (.png) and print a markdown table",
    )
    parser.add_argument(
        "--job",
        action="store_true",
        help="instead, time a batch job of one point from process start to first interval (--repeat runs)",
    )
    parser.add_argument(
        "--workflow",
        default=".",
        metavar="DIR",
        help="the workflow folder for --plan, --replan, --pipeline, --scan, --job and --flows (default: the current directory)",
    )
    parser.add_argument(
        "--flows",
        action="store_true",
        help="instead, time one flow solve of each geometry and the paper run's flows job "
        "(needs results/paper/wall_law.nc in --workflow)",
    )
    parser.add_argument(
        "--families",
        action="store_true",
        help="instead, time the forces of every family and truncation on each stream (--intervals forces)",
    )


def run(args: argparse.Namespace) -> None:
    """Measure with the options of :func:`add_arguments` and print the rates and ratios."""
    if args.scan is not None:
        from . import scan

        scan.run_scan(args.workflow, args.scan, cores=args.cores, record=args.record)
        if args.record is not None:
            scan.plot_scan_records(args.record, str(args.record).rsplit(".", 1)[0] + ".png")
            print(scan.markdown_table(args.record), end="")
        return
    if args.plan is not None or args.replan is not None or args.pipeline is not None or args.job:
        from . import pipeline

        if args.plan is not None:
            pipeline.run_plan(args.workflow, args.plan or [1_000, 10_000])
        if args.replan is not None:
            pipeline.run_replan(args.workflow, args.replan or [10_000])
        if args.pipeline is not None:
            pipeline.run_pipeline(args.workflow, args.pipeline or ["default", "paper"])
        if args.job:
            pipeline.run_job(args.workflow, args.repeat)
        return
    if args.flows:
        from .flows import run_flows

        run_flows(args.workflow, args.repeat)
        return
    if args.families:
        rates = measure_families(args.intervals, repeat=args.repeat)
        print(
            f"stickslip benchmark: forces alone, every family, one core, best of {args.repeat} "
            f"(million forces/s; goal for stream 2: >= 50, >= 80 for the default)"
        )
        streams = sorted(next(iter(rates.values())))
        print(f"  {'distribution':<36s}" + "".join(f"{'stream ' + str(s):>12s}" for s in streams))
        for name, by_stream in rates.items():
            print(f"  {name:<36s}" + "".join(f"{by_stream[s] / 1e6:12.1f}" for s in streams))
        slowest = min(rates, key=lambda name: rates[name][streams[-1]])
        print(f"slowest on stream {streams[-1]}: {slowest}, {rates[slowest][streams[-1]] / 1e6:.1f} M/s")
        return
    rates = measure(args.intervals, args.euler_intervals, args.T, repeat=args.repeat)
    print(f"stickslip benchmark: default force distribution, T' = {args.T}, one core, best of {args.repeat}")
    for name, rate in rates.items():
        unit = "million uniforms/s " if name.startswith("stream limit") else "million intervals/s"
        print(f"  {name:<46s} {rate / 1e6:10.3f} {unit}")
    from ..simulation.replicas import LANES

    limit = rates["stream limit (PCG64 random() into a buffer)"]
    kernel1, kernel = (
        rates["exact kernel alone, 1 replica"],
        rates[f"exact kernel alone, {LANES} replicas side by side"],
    )
    forces1, forces2 = rates["forces alone, stream 1"], rates["forces alone, stream 2"]
    sim1 = rates[f"simulation (forces + kernel), stream 1, {LANES} replicas"]
    sim2_one = rates["simulation (forces + kernel), stream 2, 1 replica"]
    sim2 = rates[f"simulation (forces + kernel), stream 2, {LANES} replicas"]
    print(f"ratios (a batch runs each point's replicas {LANES} side by side):")
    print(f"  exact kernel alone, {LANES} replicas            {kernel / 1e6:8.1f} M/s      (goal >= 20 M/s)")
    print(f"  forces alone, stream 2                      {forces2 / 1e6:8.1f} M/s      (goal >= 80 M/s)")
    print(f"  simulation, stream 2, {LANES} replicas          {sim2 / 1e6:8.1f} M/s      (goal >= 40 M/s)")
    print(f"  simulation / forces alone, stream 1         {sim1 / forces1:8.2f}          (goal >= 0.50)")
    print(f"  simulation / forces alone, stream 2         {sim2 / forces2:8.2f}          (goal >= 0.50)")
    print(f"  kernel, {LANES} replicas / 1 replica            {kernel / kernel1:8.2f}")
    print(f"  simulation, stream 2, {LANES} / 1 replica       {sim2 / sim2_one:8.2f}")
    print(f"  forces alone, stream 2 / stream limit       {forces2 / limit:8.2f}")
    print(f"  simulation, stream 2 / stream limit         {sim2 / limit:8.2f}")
    print(f"  simulation, stream 2 / stream 1             {sim2 / sim1:8.2f}")
    # Forces then kernel on the same intervals, nothing else: 1 / (1/f + 1/k).
    in_series = 1.0 / (1.0 / forces2 + 1.0 / kernel)
    print(
        f"  simulation, stream 2 / (forces then kernel) {sim2 / in_series:8.2f}          (1 = no cost beyond the two)"
    )
    euler = rates["Euler reference, dt = 1e-3"]
    print(f"  exact kernel (1 replica) / Euler (dt = 1e-3) {kernel1 / euler:7.0f} x        (goal >= 30 x)")


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(prog="python -m stickslip.benchmarks", description=__doc__.split("\n\n")[0])
    add_arguments(parser)
    run(parser.parse_args(argv))


if __name__ == "__main__":
    main()
