"""The neighbour windows hold every interacting pair: checked against brute force."""

import numpy as np
import pytest

from sph1d.sph.neighbours import neighbour_windows


@pytest.mark.parametrize("seed", range(6))
def test_windows_contain_every_interacting_pair(seed):
    rng = np.random.default_rng(seed)
    n = 300
    r = np.sort(rng.uniform(0.0, 1.0, n))
    # smoothing lengths varying by orders of magnitude, with abrupt jumps
    h = np.exp(rng.uniform(np.log(1e-4), np.log(5e-2), n))
    h[rng.integers(0, n, 10)] = 0.2
    lo, hi = neighbour_windows(r, h)
    d = np.abs(r[:, None] - r[None, :])
    interacting = d < h[:, None] + h[None, :]
    for i in range(n):
        js = np.flatnonzero(interacting[i])
        assert lo[i] <= js.min() and js.max() <= hi[i]


def test_windows_are_tight_on_a_lattice():
    r = np.arange(100) + 0.5
    lo, hi = neighbour_windows(r, np.full(100, 1.0))
    # |d| < 2 on a unit lattice: the nearest neighbour on each side only
    assert np.all(hi[1:-1] - lo[1:-1] == 2)


def test_windows_keep_pairs_at_the_edge_of_the_kernel():
    """On the equal-mass Sod tube (a lattice with h = 2 dx) some pairs sit at |r_i - r_j| = 2 h_ij
    to the last bit; windows built from the rounded r_i - 2 h_i lost 84 of them."""
    import sph1d

    simulation = sph1d.Simulation(sph1d.load_config("sod", n=200, overrides=["particles.spacing=equal-mass"]))
    from sph1d.sph.layout import XH, XR

    X, _ = simulation.scheme._pack(simulation.state)
    r, h = X[XR], X[XH]
    lo, hi = neighbour_windows(r, h)
    d = np.abs(r[:, None] - r[None, :])
    interacting = ~(d >= 2.0 * (0.5 * (h[:, None] + h[None, :])))
    edge = np.abs(d - (h[:, None] + h[None, :])) < 1e-15 * d.max()
    assert np.count_nonzero(edge & interacting) > 0  # the case is there
    for i in range(r.size):
        js = np.flatnonzero(interacting[i])
        assert lo[i] <= js.min() and js.max() <= hi[i]
