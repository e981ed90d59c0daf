"""The engine: the scheme bound to a configuration, the integrators, the steppers and the one run loop.

- :mod:`~sph1d.engine.scheme`: :class:`SPHScheme`, the parameter record and the plain path's rates;
- :mod:`~sph1d.engine.integrators`: Euler (the paper's), leapfrog, RK2, in a registry;
- :mod:`~sph1d.engine.steppers`: the plain, fused and block steppers side by side;
- :mod:`~sph1d.engine.threads`: how many threads the automatic choice takes (the free cores);
- :mod:`~sph1d.engine.preflight`: what is checked before a run (pistons meeting the other end, memory);
- :mod:`~sph1d.engine.watchdog`: the budgets of a run (steps, wall time, a collapsing step);
- :mod:`~sph1d.engine.simulation`: :class:`Simulation`, the run loop, checks and conservation bookkeeping.
"""
