"""The ``stickslip`` command: simulate a few points, inspect a product, run the benchmark.

    stickslip simulate 0.2 0.5 0.8 --mu 0.6438 --intervals 100000 --replicas 4
    stickslip simulate 0.5 --distribution exponential --output run.nc
    stickslip info run.nc
    stickslip distributions
    stickslip benchmark --intervals 1000000
    stickslip version

``python -m stickslip`` is the same command. The physics lives in the
package (:func:`stickslip.simulation.replicas.simulate`,
:func:`stickslip.simulation.pooling.pooled_statistics`); this module only parses
arguments and prints.

Explained in docs/guide/cli.md.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import os
import shlex
import sys
import textwrap
from collections.abc import Sequence
from pathlib import Path

from . import __version__
from .benchmarks.kernel import positive_int
from .defaults import DEFAULT_MU, DEFAULT_STREAM, STREAMS
from .workflow.planning import DEFAULT_MAX_CPU_HOURS

PROG = "stickslip"

#: Exit status of a command that could not do its work: a file it cannot
#: read or write, damaged points, a simulation over its CPU budget. A bad
#: command line, in its syntax or in any option's value, exits with
#: argparse's status 2, its usage and a message naming the option and value.
EXIT_BAD_VALUE = 1


def _checked(kind, name=None):
    """An argparse ``type``: the text as ``kind``, then checked as :func:`stickslip.simulation.replicas.simulate` checks ``name``.

    The package's message (``name = value: reason``) becomes the option's
    error, so every bad value exits as bad syntax does.
    """

    def parse(text: str):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"invalid {kind.__name__} value: {text!r}") from None
        if name is None:
            return value
        from .simulation.parameters import check_T, check_value

        try:
            return float(check_T(value)[0]) if name == "T" else check_value(name, value)
        except ValueError as error:
            raise argparse.ArgumentTypeError(str(error)) from None

    parse.__name__ = kind.__name__  # argparse names the type in its messages
    return parse


def _distribution_argument(text: str):
    """``--distribution`` value: a JSON mapping, or a bare family name, that makes a distribution."""
    from .forces.distributions import make_distribution

    text = text.strip()
    spec = text
    if text.startswith("{"):
        try:
            spec = json.loads(text)
        except json.JSONDecodeError as error:
            raise argparse.ArgumentTypeError(f"not valid JSON ({error.msg} at character {error.pos}): {text}") from None
        if not isinstance(spec, dict):
            raise argparse.ArgumentTypeError(f"must be a JSON object or a family name: {text}")
    try:
        make_distribution(spec)
    except (ValueError, OSError) as error:  # OSError: an empirical family's data file
        raise argparse.ArgumentTypeError(str(error)) from None
    return spec


def _output_argument(text: str) -> str:
    """``--output`` value: a file in a folder that exists, and not something other than a regular file."""
    from .storage import check_target

    folder = Path(text).parent
    if not folder.is_dir():
        what = "is not a folder" if folder.exists() else "does not exist"
        raise argparse.ArgumentTypeError(f"{text}: the folder {folder} {what} (create it first)")
    try:
        check_target(text)
    except FileExistsError as error:
        raise argparse.ArgumentTypeError(error.strerror) from None
    return text


def _stream_argument(text: str) -> int:
    """``--stream`` value: a force stream version of :data:`stickslip.forces.distributions.STREAMS`."""
    from .forces.distributions import check_stream

    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"invalid int value: {text!r}") from None
    try:
        return check_stream(value)
    except ValueError as error:
        raise argparse.ArgumentTypeError(str(error)) from None


def _replicas_argument(text: str) -> int:
    """``--replicas`` value: an integer of at least ``MIN_REPLICAS``, as the pipeline's ``grid.replicas``."""
    from .simulation.pooling import MIN_REPLICAS

    value = positive_int(text)
    if value < MIN_REPLICAS:
        raise argparse.ArgumentTypeError(
            f"{value}: at least {MIN_REPLICAS} replicas are needed, the standard errors come from their spread "
            "(the pipeline's grid.replicas asks the same)"
        )
    return value


def _hours(text: str) -> float:
    """``--max-cpu-hours`` value: a finite number of hours > 0."""
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"must be a finite number of hours > 0: {text}")
    return value


#: The arguments of ``stickslip simulate``, in the order --help lists them: (names, keywords of add_argument).
_SIMULATE_ARGUMENTS = (
    (
        ("T",),
        {
            "type": _checked(float, "T"),
            "nargs": "+",
            "metavar": "T'",
            "help": "mean rescaled tangential forces, each in [0, 1)",
        },
    ),
    (
        ("--mu",),
        {
            "type": _checked(float, "mu"),
            "default": DEFAULT_MU,
            "help": f"particle-wall friction coefficient (default: {DEFAULT_MU:g}, the pipeline's paper run's; "
            "the paper does not state it)",
        },
    ),
    (
        ("--intervals",),
        {
            "type": positive_int,
            "default": 100_000,
            "help": "rearrangement intervals averaged over per replica (default: 100000)",
        },
    ),
    (
        ("--burn-in",),
        {
            "type": _checked(int, "burn_in"),
            "default": 1_000,
            "help": "leading intervals discarded, the run starts at rest (default: 1000)",
        },
    ),
    (
        ("--replicas",),
        {
            "type": _replicas_argument,
            "default": 8,
            "help": "independent replicas, at least 2: the standard errors come from their spread (default: 8)",
        },
    ),
    (
        ("--seed",),
        {"type": _checked(int, "seed"), "default": 0, "help": "base seed of the replicas' streams (default: 0)"},
    ),
    (
        ("--distribution",),
        {
            "type": _distribution_argument,
            "default": None,
            "metavar": "SPEC",
            "help": "distribution of the fluctuating force's nodes: a family name (see `stickslip distributions`) "
            'or a JSON spec such as \'{"family": "mueth", "b": 0.75, "truncate": [0.2, null]}\' '
            "(default: mueth with a=3, b=0.75, beta=1.5)",
        },
    ),
    (
        ("--fluctuating",),
        {
            "choices": ("P", "T"),
            "default": "P",
            "help": "which force fluctuates: the normal force P (the paper) or the tangential force T (default: P)",
        },
    ),
    (
        ("--integrator",),
        {
            "type": _checked(str, "integrator"),
            "default": "exact",
            "help": "exact (event-driven, the default) or euler-<dt>, forward Euler with step dt in t' (e.g. euler-0.01)",
        },
    ),
    (
        ("--tau",),
        {"type": _checked(float, "tau"), "default": 1.0, "help": "rearrangement time in t' (default: 1, the paper's)"},
    ),
    (
        ("--stream",),
        {
            "type": _stream_argument,
            "default": DEFAULT_STREAM,
            "help": f"force stream version: which exact sampler draws the forces (default: {DEFAULT_STREAM}, that of every "
            "pipeline run, so that a point of the pipeline comes out the same; 1 reproduces points made before "
            "version 2). " + "; ".join(f"{k}: {v}" for k, v in STREAMS.items()),
        },
    ),
    (
        ("--max-cpu-hours",),
        {
            "type": _hours,
            "default": DEFAULT_MAX_CPU_HOURS,
            "metavar": "H",
            "help": "refuse, before it starts, a simulation estimated to take more than H CPU-hours at the "
            "pipeline's measured rates (stickslip.workflow.planning); raise it to confirm a long one "
            f"(default: {DEFAULT_MAX_CPU_HOURS:g}, the pipeline's max_cpu_hours)",
        },
    ),
    (
        (
            "--output",
            "-o",
        ),
        {
            "type": _output_argument,
            "metavar": "FILE.nc",
            "help": "write the per-replica dataset (with provenance attributes) to this NetCDF file instead of printing; "
            "its folder must exist; an existing FILE.nc is replaced only if it is a regular file",
        },
    ),
)


def _add_simulate(subparsers) -> None:
    parser = subparsers.add_parser(
        "simulate",
        help="simulate a few T' and print <V'>, theta' and the sliding fraction",
        description=textwrap.fill(
            "Simulate one particle at each mean rescaled tangential force T' (exact event-driven "
            "integration, independent replicas with their own force streams) and print, per T', "
            "the time-averaged slip velocity <V'>, the wall granular temperature theta', their "
            "standard errors over replicas, and the fraction of time spent sliding. With --output, "
            "write the per-replica results as NetCDF instead.",
            width=79,
            break_on_hyphens=False,
        ),
        # Raw, so that the examples keep their lines; the description is wrapped above.
        epilog=(
            "examples:\n"
            "  stickslip simulate 0.2 0.5 0.8 --intervals 100000 --replicas 4 --seed 1\n"
            '  stickslip simulate 0.5 --distribution \'{"family": "gamma", "k": 3}\'\n'
            "  stickslip simulate 0.5 --distribution exponential --fluctuating T --output run.nc"
        ),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    for names, keywords in _SIMULATE_ARGUMENTS:
        parser.add_argument(*names, **keywords)
    parser.set_defaults(run=_run_simulate)


def _add_info(subparsers) -> None:
    parser = subparsers.add_parser(
        "info",
        help="show a NetCDF product's provenance, dimensions and variables",
        description=(
            "Print a NetCDF product's global attributes (its provenance: code version, git commit, "
            "parameters, seeds), its dimensions, and each coordinate and variable with its "
            "long_name and units."
        ),
    )
    parser.add_argument("file", metavar="FILE.nc", help="a NetCDF file written by stickslip or the pipeline")
    parser.set_defaults(run=_run_info)


def _add_distributions(subparsers) -> None:
    parser = subparsers.add_parser(
        "distributions",
        help="list the force distribution families and their default parameters",
        description=(
            "List the families accepted by --distribution and the pipeline's `distribution` key, "
            "with their default raw shape parameters and the support, mean and variance of the "
            "unit-mean law those defaults give."
        ),
    )
    parser.set_defaults(run=_run_distributions)


def _add_benchmark(subparsers) -> None:
    from .benchmarks import kernel as benchmark

    parser = subparsers.add_parser(
        "benchmark",
        help="measure the speed of the exact kernel (python -m stickslip.benchmarks)",
        # The module docstring's first paragraph says what is measured, the last what a user learns from it.
        description=benchmark.__doc__.split("\n\n")[0].replace("\n", " "),
        epilog=benchmark.__doc__.strip().split("\n\n")[-1].replace("\n", " "),
    )
    benchmark.add_arguments(parser)
    parser.set_defaults(run=lambda args, argv: benchmark.run(args))


def _add_verify(subparsers) -> None:
    parser = subparsers.add_parser(
        "verify",
        help="find damaged or misplaced points and leftover temporary files (and remove them)",
        description=(
            "Check every point file under RESULTS/points against the sha256 and size recorded when it was "
            "written (its .sha256 file), and its recorded parameters against those its path names, and list "
            "those that differ, are unreadable or lack a checksum. Also list the temporary files "
            "(.NAME.XXXXXXXX.tmp.SUFFIX) under RESULTS that writes killed before they finished left behind, "
            "and the points of each run in RESULTS (its config.yaml) that are missing. "
            "With --remove, delete both (damaged points with their checksums): the next snakemake run "
            "re-simulates exactly those points. A temporary file may also belong to a write under way: run "
            "--remove when no run writes into RESULTS (such a write would fail, and its job have to be rerun). "
            "A file under RESULTS/points whose path is not a point's (points/DISTRIBUTION/CURVE/T<T'>.nc) is "
            "listed and never removed. Exit status 1 when damaged points, temporary files or missing points remain (without --remove)."
        ),
    )
    parser.add_argument("results", nargs="?", default="results", help="the results folder (default: results)")
    parser.add_argument(
        "--remove",
        action="store_true",
        help="delete the damaged points, their checksum files and the leftover temporary files",
    )
    parser.set_defaults(run=_run_verify)


def _add_version(subparsers) -> None:
    parser = subparsers.add_parser(
        "version", help="print the installed stickslip version", description="Print the installed stickslip version."
    )
    parser.set_defaults(run=lambda args, argv: print(f"{PROG} {__version__}"))


def build_parser() -> argparse.ArgumentParser:
    """The ``stickslip`` argument parser, one subcommand per task."""
    parser = argparse.ArgumentParser(
        prog=PROG,
        description=(
            "Stick-slip of one particle under a fluctuating normal force (Artoni, Canu & Santomaso, "
            "'Effective boundary conditions for dense granular flows'). The full pipeline runs with "
            "snakemake; this command runs single simulations and inspects its products."
        ),
        epilog="`stickslip COMMAND --help` describes each command.",
    )
    parser.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for add in (_add_simulate, _add_info, _add_distributions, _add_benchmark, _add_verify, _add_version):
        add(subparsers)
    return parser


# ---------------------------------------------------------------------------
# Commands
# ---------------------------------------------------------------------------


def _format_number(value: float) -> str:
    return "nan" if not math.isfinite(value) else f"{value:.6g}"


def _print_table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> None:
    widths = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(header)]
    print("  ".join(h.rjust(w) for h, w in zip(header, widths)))
    for row in rows:
        print("  ".join(cell.rjust(w) for cell, w in zip(row, widths)))


def _run_simulate(args, argv: Sequence[str]) -> None:
    from .simulation.parameters import check_parameters
    from .simulation.pooling import pooled_statistics
    from .simulation.replicas import simulate
    from .storage import check_target
    from .workflow.planning import check_cli_budget, cpu_seconds

    # The values first, so that the estimate is made of valid ones only.
    check_parameters(
        args.T,
        args.mu,
        args.intervals,
        args.burn_in,
        args.replicas,
        args.tau,
        args.fluctuating,
        args.integrator,
        args.seed,
    )
    seconds = cpu_seconds(
        replicas=args.replicas,
        intervals=args.intervals,
        burn_in=args.burn_in,
        integrator=args.integrator,
        tau=args.tau,
        stream=args.stream,
        n_T=len(args.T),
    )
    check_cli_budget(seconds / 3600, args.max_cpu_hours)
    if args.output is not None:
        check_target(args.output)  # before the simulation, not after it
    ds = simulate(
        args.T,
        mu=args.mu,
        distribution=args.distribution,
        intervals=args.intervals,
        burn_in=args.burn_in,
        replicas=args.replicas,
        seed=args.seed,
        tau=args.tau,
        fluctuating=args.fluctuating,
        integrator=args.integrator,
        stream=args.stream,
    )
    if args.output is not None:
        from . import provenance
        from .netcdf import write_dataset

        ds.attrs.update(provenance.attributes())
        ds.attrs["command"] = shlex.join([PROG, *argv])
        write_dataset(ds, args.output)
        print(f"wrote {args.output}: {ds.sizes['T']} T' x {ds.sizes['replica']} replicas")
        return

    ordered = ds.transpose("T", "replica")
    pooled = pooled_statistics(ordered.velocity_mean.values, ordered.velocity_square_mean.values)
    sliding = ordered.sliding_fraction.mean("replica").values
    print(
        f"# {ds.attrs['distribution_label']}, {ds.attrs['fluctuating_force']} fluctuating, mu = {args.mu:g}, "
        f"tau = {args.tau:g}; {args.replicas} replicas x {args.intervals} intervals, seed {args.seed}, "
        f"stream {args.stream}"
    )
    rows = [
        [
            f"{T:g}",
            *(_format_number(pooled[k][i]) for k in ("V", "V_se", "theta", "theta_se")),
            _format_number(sliding[i]),
        ]
        for i, T in enumerate(ordered["T"].values)
    ]
    _print_table(["T'", "<V'>", "SE", "theta'", "SE", "sliding"], rows)


def _printable(value) -> str:
    """A file's text as ``info`` prints it, what a terminal would act on shown as Python escapes.

    Escape sequences, other control characters and line breaks: a file cannot
    write to the terminal, nor fake lines of the listing.
    """
    return "".join(c if c.isprintable() else c.encode("unicode_escape").decode("ascii") for c in str(value))


def _describe_variable(name, var) -> str:
    dims = ", ".join(map(_printable, var.dims)) if var.dims else "scalar"
    long_name = var.attrs.get("long_name", "")
    units = var.attrs.get("units")
    text = f"  {_printable(name)} ({dims}) {var.dtype}"
    if long_name:
        text += f": {_printable(long_name)}"
    if units is not None:
        text += f" [{_printable(units)}]"
    return text


def _run_info(args, argv: Sequence[str]) -> None:
    from .netcdf import read_dataset

    ds = read_dataset(args.file)
    print(_printable(args.file))
    print("attributes:")
    for key, value in ds.attrs.items():
        print(f"  {_printable(key)}: {_printable(value)}")
    print("dimensions:")
    for dim, size in ds.sizes.items():
        print(f"  {_printable(dim)}: {size}")
    print("coordinates:")
    for name, var in ds.coords.items():
        print(_describe_variable(name, var))
    print("variables:")
    for name, var in ds.data_vars.items():
        print(_describe_variable(name, var))


def _run_distributions(args, argv: Sequence[str]) -> None:
    from .forces.distributions import DEFAULT_SPEC, FAMILIES, make_distribution

    rows = []
    for family, family_class in FAMILIES.items():
        if not family_class.reads_data:
            law = make_distribution({"family": family})
            lo, hi = law.support
            rows.append(
                [
                    family + (" (default)" if family == DEFAULT_SPEC["family"] else ""),
                    ", ".join(f"{k}={v:g}" for k, v in family_class.parameters.items()) or "-",
                    f"[{lo:.4g}, inf)" if math.isinf(hi) else f"[{lo:.4g}, {hi:.4g}]",
                    f"{law.mean:.6g}",
                    f"{law.variance:.6g}",
                ]
            )
        else:  # built from a data file: nothing to show without one
            rows.append([family, "file=PATH (docs/guide/forces.md)", "from the data", "-", "-"])
    print('Force families (unit-mean law of the default parameters; any family takes "truncate": [f_min, f_max]):')
    _print_table(["family", "parameters", "support", "mean", "variance"], rows)


def _run_verify(args, argv: Sequence[str]) -> int:
    from .products.integrity import checksum_path, is_point_path, not_points, scan
    from .storage import leftover_temporaries

    if not Path(args.results, "points").is_dir():
        raise ValueError(f"results = {args.results!r}: there is no {Path(args.results, 'points')} folder")
    # Someone else's files where the points are: named, never removed.
    foreign = not_points(args.results)
    for path in foreign:
        print(f"{path}: not a point of this project (its path names none): left as it is")
    damaged = scan(args.results)
    for point, problem in damaged:
        print(problem.split("; ")[0])
        if args.remove:
            point.unlink(missing_ok=True)
            checksum_path(point).unlink(missing_ok=True)
    leftovers = leftover_temporaries(args.results)
    for leftover in leftovers:
        with contextlib.suppress(FileNotFoundError):  # its write may have finished since
            size = leftover.stat().st_size
            print(f"{leftover}: temporary file of a write that did not finish ({size / 1e6:.3g} MB)")
            if args.remove:
                leftover.unlink()
    total = sum(1 for path in Path(args.results, "points").rglob("*.nc") if is_point_path(path, args.results))
    missing = _report_missing_points(args.results)
    if args.remove:
        if damaged:
            print(f"removed {len(damaged)} of {total + len(damaged)} points: the next snakemake run re-simulates them")
        if leftovers:
            print(f"removed {len(leftovers)} temporary files")
    if not damaged:
        print(f"all {total} points match their checksums and their names")
    if args.remove or not (damaged or leftovers or missing):
        return 0
    if damaged:
        print(f"{len(damaged)} of {total} points are damaged: `{PROG} verify --remove {args.results}` deletes them")
    if leftovers:
        print(f"{len(leftovers)} temporary files: `{PROG} verify --remove {args.results}` deletes them")
    return EXIT_BAD_VALUE


def _report_missing_points(results) -> int:
    """Print each run's missing points (a removed point, a run interrupted before it); how many."""
    from .products.integrity import missing_points

    missing = missing_points(results)
    for run, point in missing:
        print(f"{point}: missing (a point of run {run}): the next snakemake run of {run} simulates it")
    if missing:
        print(f"{len(missing)} points of the runs in {results} are missing")
    return len(missing)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``stickslip`` command.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments after the program name; default ``sys.argv[1:]``.

    Returns
    -------
    int
        Exit status: 0 on success, 1 when the package refused a value (the
        message, naming the parameter, goes to stderr) or, with no message,
        when the reader of the output closed it (``| head``). Bad syntax
        exits with status 2 through argparse.
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        status = args.run(args, argv)
        sys.stdout.flush()  # here, so that a closed pipe is seen below and not at exit
    except BrokenPipeError:
        # The reader went away (`stickslip info ... | head`): nothing to say, and
        # nothing more to flush at exit, where Python would report it again.
        with contextlib.suppress(AttributeError, OSError, ValueError):
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_BAD_VALUE
    except (ValueError, OSError) as error:
        # The package's ValueErrors name the parameter and the reason; an
        # OSError here is a file that cannot be read or written.
        print(f"{PROG} {args.command}: error: {error}", file=sys.stderr)
        return EXIT_BAD_VALUE
    return status or 0
