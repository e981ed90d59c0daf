"""Verification: particles against exact and reference solutions.

- :mod:`~sph1d.verify.analysis`: the smooth SPH fields on a grid, L1 norms, practical orders;
- :mod:`~sph1d.verify.comparison`: what a run is compared with (exact solution or grid reference);
- :mod:`~sph1d.verify.studies`: convergence studies over resolutions;
- :mod:`~sph1d.verify.sweep`: parameter sweeps over any configuration keys;
- :mod:`~sph1d.verify.executor`: where the runs of a study go (local worker processes or a Dask cluster);
- :mod:`~sph1d.verify.paper`: every figure and table of the paper, and the report.
"""
