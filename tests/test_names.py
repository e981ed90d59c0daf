"""Every registry's names are typed once (sph1d.names): the implementations and the configuration agree with them."""

import dataclasses

import numpy as np
import pytest

from sph1d import names
from sph1d.config import Config, ConfigError, set_value
from sph1d.engine.integrators import INTEGRATORS
from sph1d.model.boundaries import BOUNDARIES
from sph1d.model.eos import EOS
from sph1d.sph import kernels
from sph1d.sph.eos import pressure_and_sound_speed

REGISTRIES = [
    (names.EOS, EOS),
    (names.BOUNDARIES, BOUNDARIES),
    (names.INTEGRATORS, INTEGRATORS),
]


@pytest.mark.parametrize("registry,implemented", REGISTRIES, ids=lambda r: getattr(r, "key", ""))
def test_the_implementations_are_the_named_ones_in_order(registry, implemented):
    assert list(implemented) == list(registry)


def test_every_eos_class_has_the_code_of_its_name():
    for name, cls in EOS.items():
        assert cls.code == names.EOS.code(name)


def test_every_named_kernel_has_its_constants_and_a_shape():
    for name in names.KERNELS:
        code = names.KERNELS.code(name)
        assert code in kernels.BREAKPOINTS and np.all(np.isfinite(kernels.SIGMA[code]))
        for dim in (1, 2, 3):
            assert np.isfinite(kernels.wd(code, dim, 0.5, 1.0))
    # a code with no kernel is not silently another kernel
    assert np.isnan(kernels.shape(len(names.KERNELS), 1, 0.5)[0])


def test_every_named_eos_is_compiled_and_an_unknown_code_gives_nan():
    rho, e = np.array([1.0]), np.array([2.0])
    for name in names.EOS:
        p, c = pressure_and_sound_speed(names.EOS.code(name), np.array([1.4, 0.1]), rho, e)
        assert np.isfinite(p[0]) and np.isfinite(c[0])
    p, c = pressure_and_sound_speed(len(names.EOS), np.array([1.4, 0.1]), rho, e)
    assert np.isnan(p[0]) and np.isnan(c[0])


CHOICES = {
    ("eos", "kind"): names.EOS,
    ("boundaries", "left"): names.BOUNDARIES,
    ("boundaries", "right"): names.BOUNDARIES,
    ("time", "integrator"): names.INTEGRATORS,
    ("time", "stepping"): names.STEPPINGS,
    ("sph", "formulation"): names.FORMULATIONS,
    ("sph", "kernel"): names.KERNELS,
    ("sph", "viscosity"): names.VISCOSITIES,
    ("sph", "energy"): names.ENERGIES,
    ("sph", "switch"): names.SWITCHES,
    ("sph", "density"): names.DENSITIES,
    ("sph", "smoothing"): names.SMOOTHINGS,
    ("sph", "scheme"): names.SCHEMES,
    ("engine", "path"): names.ENGINE_PATHS,
}


@pytest.mark.parametrize("section,key", list(CHOICES))
def test_the_configuration_offers_the_names_of_the_registry(section, key):
    registry = CHOICES[section, key]
    field = {f.name: f for f in dataclasses.fields(type(getattr(Config(), section)))}[key]
    assert field.metadata["choices"] == tuple(registry)
    for name in registry:  # the doc names every choice and its meaning
        assert f"{name} ({registry[name]})" in field.metadata["doc"]
    config = Config()
    for name in registry:
        set_value(config, f"{section}.{key}", name)
    with pytest.raises(ConfigError, match=f"{section}.{key} = 'nonsense' is not one of"):
        set_value(config, f"{section}.{key}", "nonsense")


def test_a_code_names_the_key_and_the_known_names():
    with pytest.raises(ValueError, match=r"sph.kernel = 'gauss' is not one of cubic, quintic, wendland_c2 or wendland_c4"):
        names.KERNELS.code("gauss")
    with pytest.raises(ValueError, match="not the code of any"):
        names.KERNELS.name(7)
    with pytest.raises(RuntimeError, match=r"not implemented \['wendland_c2', 'wendland_c4'\]"):
        names.KERNELS.require(["cubic", "quintic"], "three kernels")
