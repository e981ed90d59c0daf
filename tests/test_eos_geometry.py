"""Equations of state and geometry helpers."""

import math

import numpy as np
import pytest

from sph1d.model.eos import EOS, IdealGas, Isothermal, StiffenedGas
from sph1d.model.geometry import geometry_index, geometry_name, shell_volume, shell_width


@pytest.mark.parametrize("eos", [IdealGas(1.4), IdealGas(5 / 3), StiffenedGas(4.4, 6e8)])
def test_pressure_round_trip(eos):
    rho = np.array([0.125, 1.0, 7.3])
    p = np.array([0.1, 1.0, 1e3])
    e = eos.energy_from_pressure(rho, p)
    p2, c = eos.evaluate(rho, e)
    # P = (gamma-1) rho E - gamma p_inf loses the digits of gamma p_inf to cancellation
    scale = p + eos.gamma * getattr(eos, "p_inf", 0.0)
    assert np.all(np.abs(p2 - p) <= 1e-14 * scale)
    assert c == pytest.approx(np.sqrt(eos.gamma * (p + getattr(eos, "p_inf", 0.0)) / rho), rel=1e-12)


def test_isothermal_sound_speed_may_vary_in_time():
    eos = Isothermal(lambda t: 1.0 + t)
    p, c = eos.evaluate(np.array([2.0, 3.0]), np.zeros(2), t=0.5)
    assert c == pytest.approx([1.5, 1.5])
    assert p == pytest.approx([4.5, 6.75])
    assert not eos.uses_energy


@pytest.mark.parametrize("bad", [1.0, 0.5, -1.0, math.nan])
def test_gamma_at_most_one_is_rejected(bad):
    with pytest.raises(ValueError, match=r"eos.gamma = .* must be a number > 1"):
        IdealGas(bad)


def test_registry_names():
    assert set(EOS) == {"ideal", "isothermal", "stiffened"}


def test_geometry_names_and_indices():
    assert [geometry_index(g) for g in ("planar", "cylindrical", "spherical")] == [0, 1, 2]
    assert geometry_name(2) == "spherical"
    with pytest.raises(ValueError, match="nu = 3"):
        geometry_index(3)


@pytest.mark.parametrize("nu", [0, 1, 2])
def test_shell_width_inverts_shell_volume(nu):
    r = np.array([0.6, 1.0, 3.0, 50.0])
    width = np.array([0.2, 0.5, 0.1, 2.0])
    volume = shell_volume(r - width / 2, r + width / 2, nu)
    assert shell_width(r, volume, nu) == pytest.approx(width, rel=1e-12)


@pytest.mark.parametrize("nu", [1, 2])
def test_shell_width_of_a_ball_at_the_centre(nu):
    # a particle whose shell would reach past the centre is a ball; its width is the ball's radius
    volume = shell_volume(0.0, 0.4, nu)
    assert shell_width(np.array([0.0, 0.1, 0.2]), np.full(3, volume), nu) == pytest.approx(0.4)
