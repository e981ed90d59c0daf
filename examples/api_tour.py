"""A short tour of the sph1d Python API: run, compare, vary, converge.

    python examples/api_tour.py
"""

import sph1d
from sph1d.exact import NohSolver
from sph1d.verify.studies import convergence_study

# 1. the paper's spherical Riemann problem, compared with the grid reference
config = sph1d.load_config("sod", nu=2)
simulation = sph1d.Simulation(config)
result = simulation.run()
comparison, profile, l1 = simulation.compare(result.final)
print(f"spherical Sod, N = {config.particles.n}: L1(rho) = {l1:.3e} against the {comparison.label}, "
      f"energy {result.balance.energy_imbalance:+.1e}")

# 2. the same with the paper's own formulation and twice the particles
config = sph1d.load_config("sod", nu=2, n=600, overrides=["sph.formulation=paper"])
simulation = sph1d.Simulation(config)
print("  paper formulation, N = 600:", f"{simulation.compare(simulation.run().final)[2]:.3e}")

# 3. an exact solution on its own
noh = NohSolver(geometry="cylindrical", gamma=1.4)
solution = noh([0.05, 0.1, 0.5], t=0.6)
print("cylindrical Noh, gamma 1.4:", solution.density, "shock at", solution.jumps["shock"])

# 4. a small convergence study of the planar shock tube
study = convergence_study(sph1d.load_config("sod"), n0=100, levels=3)
print("Sod:", [f"{e:.2e}" for e in study.l1], "orders", [f"{a:.2f}" for a in study.orders])
