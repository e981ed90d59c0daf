"""The named schemes: whole sets of numerical choices, each chosen by one name (``sph.scheme``).

A scheme is a mapping ``"section.key" -> value``, one entry per field, and
every scheme sets the same fields (the keys of ``VALUES[DEFAULT]``), so that
what a scheme gives never depends on what was set before it.  The names and
their one-line docs are :data:`sph1d.names.SCHEMES`; :mod:`sph1d.config`
checks at import that these mappings match them, applies a scheme where one
is named (its fields, then every field given explicitly beside it or later:
:func:`sph1d.config.set_value`), and takes the schema's defaults of these
fields from the default scheme.  What is not numerics of the discretisation
stays out of the schemes: a problem's own choices (``sph.xsph`` of the blast
waves, the block steps of the point explosion), the Courant number, the
engine.  Problem modules set no field of a scheme (a test checks), so a run
that names no scheme runs the default scheme exactly.

``DEFAULT`` is ``best``: ``classic`` (sph1d's measured choices before the
schemes existed) with the radial viscosity, measured against ``classic`` in
docs/engine.md (section 7): Noh's sphere 2-3 times closer to the exact
density, planar runs the same.  The compatible energy update (total energy
to round-off) is not in it yet: in the cold inflow of Noh's cylinder it can
take a particle's energy below zero (-1e-9) where the viscosity switches on.  The conductivity stays off: it halves the pressure blip of a contact
and lifts the density at Noh's centre, but smears contacts (Sod's L1 +36 %
at 0.5).  The viscosity switch stays off: on ``best`` it brings both Sod tubes
closer but the blast waves 15 % further from the reference (Cullen & Dehnen's
kind, ``sph.switch``: 21 %; no scheme takes it, docs/engine.md 7.3).  ``sharp`` is
``best`` with Wendland's C4 kernel at h = 1.6 spacings, a softer viscosity
(beta 0.5, eta 0.3) and the viscosity switch (floor 0.1): closer to the
exact solution on Noh (all three geometries), planar Sod, the blast waves
and Guderley, worse on the spherical Sod tube, and the neighbouring
viscosities (beta 0.25 or 1 with eta 0.3) break Guderley's reflected shock
at the centre, so it is offered, not the default.  ``implosion`` is ``sharp`` with the
conductivity at 0.5: at the centre of Noh's implosion the density of the innermost shells comes
to 51 of the exact 64 at N = 2500 (27 with ``sharp``), and Guderley's reflected shock is 16 %
closer, but contacts are smeared (planar Sod 37 % and the blast waves 3.7 times further), so it
is a scheme for implosions only.  Write a value as the field's type (2.0, not 2, for a float).
"""

DEFAULT = "best"

VALUES = {
    # docs/reproduction.md, "What the paper does not state": kernel, h and the smoothing are sph1d's choices
    "paper": {
        "sph.formulation": "paper",      # classical pairs with linear masses, averaged kernels near the axis
        "sph.kernel": "cubic",           # "a classical symmetric kernel"
        "sph.density": "continuity",     # eq. (2)
        "sph.h_factor": 2.0,
        "sph.smoothing": "spacing",
        "sph.alpha": 1.0,
        "sph.beta": 2.0,
        "sph.eta": 0.1,
        "sph.axis_factor": 2.0,          # the averaged kernels for r < 2h
        "sph.viscosity": "paper",        # Kuropatenko's, on the jump of w = r^nu u
        "sph.energy": "standard",        # eq. (4)
        "sph.conductivity": 0.0,
        "sph.switch": "morris_monaghan",
        "sph.switch_floor": 1.0,         # no viscosity switch
        "sph.switch_decay": 0.1,
        "time.integrator": "euler",      # the explicit step, r moved with the new velocity
    },
    "classic": {
        "sph.formulation": "omang",
        "sph.kernel": "cubic",
        "sph.density": "summation",
        "sph.h_factor": 2.0,
        "sph.smoothing": "spacing",
        "sph.alpha": 1.0,
        "sph.beta": 2.0,
        "sph.eta": 0.1,
        "sph.axis_factor": 3.0,
        "sph.viscosity": "paper",
        "sph.energy": "standard",
        "sph.conductivity": 0.0,
        "sph.switch": "morris_monaghan",
        "sph.switch_floor": 1.0,
        "sph.switch_decay": 0.1,
        "time.integrator": "leapfrog",
    },
}

# best: classic and what the measurements of docs/engine.md (section 7) changed
VALUES["best"] = {
    **VALUES["classic"],
    "sph.viscosity": "radial",  # on the jump of u, weighted to the outer particle
    # sph.energy stays standard: the compatible update can take cold gas below zero (docs/engine.md, 7)
}

# sharp: best with the kernel, h and viscosity of the measurements of docs/engine.md (section 7.1), and the
# viscosity switch (section 7.2)
VALUES["sharp"] = {
    **VALUES["best"],
    "sph.kernel": "wendland_c4",
    "sph.h_factor": 1.6,
    "sph.beta": 0.5,
    "sph.eta": 0.3,
    "sph.switch_floor": 0.1,
}

# implosion: sharp with the conductivity that cures the wall heating of Noh's centre (docs/engine.md, section 7.4)
VALUES["implosion"] = {
    **VALUES["sharp"],
    "sph.conductivity": 0.5,
}
