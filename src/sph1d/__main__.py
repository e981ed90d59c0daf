"""``python -m sph1d`` is the ``sph1d`` command."""

from sph1d.cli import command

command()
