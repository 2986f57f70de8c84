"""The defaults the package shares with the pipeline, in a module that imports nothing.

What a user gets when not saying: the force stream and the friction
coefficient of the pipeline's paper run (config/config.yaml, which a test
holds to these values). :mod:`stickslip.forces.distributions` and
:mod:`stickslip.simulation.replicas` re-export them; the ``stickslip`` command reads
them from here, so that its ``--help`` needs neither numpy's nor numba's
import time.
"""

#: Force stream versions: which sampler turns a generator's uniforms into
#: force nodes. Results of different versions are different numbers.
STREAMS = {
    1: "the family's own exact sampler (rejection for mueth, numpy's generator methods, or the inverse cdf)",
    2: "exact table-driven rejection (stickslip.forces.table_sampler: alias table over a piecewise-constant "
    "majorant of the pdf, the family's own sampler beyond it)",
}

#: The stream the package draws when it is not told one: that of every
#: shipped run (``stream`` in config/config.yaml), so that
#: :func:`stickslip.simulation.replicas.simulate` and ``stickslip simulate`` reproduce
#: the pipeline's points. Ask for stream 1 by name to reproduce a point made
#: before version 2.
DEFAULT_STREAM = 2

#: The stream of whatever does not name one: a point file without a
#: ``force_stream`` attribute, a point path without a ``_stream<N>`` suffix,
#: a run config without a ``stream`` key. All of them were made before
#: stream versions existed, with version 1, and keep their names and stamps.
UNMARKED_STREAM = 1

#: The friction coefficient of the pipeline's paper run (``grid.mu`` of
#: config/config.yaml): mu_2 = tan 32.76 deg of Jop et al.'s glass beads, to
#: four digits; the paper does not state its mu. The default of
#: :func:`stickslip.simulation.replicas.simulate` and of ``stickslip simulate --mu``,
#: as all their other defaults are the paper run's: without ``--mu`` the
#: command reproduces the pipeline's curve.
DEFAULT_MU = 0.6438
