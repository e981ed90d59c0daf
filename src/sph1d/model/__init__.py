"""The physical set-up of a run, plain Python: geometry, equation of state, boundaries, initial particles.

- :mod:`~sph1d.model.geometry`: the index nu, shell volumes (a leaf: the exact
  and reference solvers use it);
- :mod:`~sph1d.model.eos`, :mod:`~sph1d.model.boundaries`: the registries of
  equations of state and of boundaries;
- :mod:`~sph1d.model.setup`: the EOS and the two ends of a configuration;
- :mod:`~sph1d.model.initial`: the initial particles.

Nothing here is compiled or knows the SPH engine.
"""
