"""What the package and its pipeline cost: ``stickslip benchmark`` (:mod:`stickslip.benchmarks.kernel`).

The kernel's and the forces' speed (:mod:`~stickslip.benchmarks.kernel`), the
pipeline's own costs (:mod:`~stickslip.benchmarks.pipeline`), a scan's cost
stage by stage (:mod:`~stickslip.benchmarks.scan`) and the flows'
(:mod:`~stickslip.benchmarks.flows`). They measure the stages below them and
print figures; nothing of the pipeline imports them.
"""
