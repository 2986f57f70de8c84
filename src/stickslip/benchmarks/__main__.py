"""``python -m stickslip.benchmarks``: what ``stickslip benchmark`` measures (:mod:`stickslip.benchmarks.kernel`)."""

from .kernel import main

main()
