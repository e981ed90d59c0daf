"""The compiled loops (numba): everything that runs per particle or per pair, and nothing else.

- :mod:`~sph1d.sph.layout`: the parameter records and the named rows and slots of the arrays (no numba);
- :mod:`~sph1d.sph.kernels`, :mod:`~sph1d.sph.averaged`: the kernels, and their shell and ring averages;
- :mod:`~sph1d.sph.physics`: the pair physics and every per-particle formula, each written once;
- :mod:`~sph1d.sph.eos`, :mod:`~sph1d.sph.ghosts`, :mod:`~sph1d.sph.neighbours`: pressure, images, neighbours;
- :mod:`~sph1d.sph.gather`: the readable gather loops (the plain path);
- :mod:`~sph1d.sph.tiles`: the vectorised offset-major loops over tiles of particles;
- :mod:`~sph1d.sph.fused`: one time step in one compiled call, serial or threaded;
- :mod:`~sph1d.sph.substeps`: the block time steps (chunks of particles on their own steps);
- :mod:`~sph1d.sph.variants`: one function compiled serially and with threads.

These modules know nothing of problems, files or the command line.
"""
