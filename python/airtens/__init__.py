"""airtens from Python: tensegrity kites on the airtens engine.

>>> import airtens
>>> world = airtens.World(wind=6.0)
>>> kite = world.add_kite(airtens.Design.load("assets/kites/reference.kite.ron"))
>>> world.step(64)
>>> world.sample(kite)["elevation"]  # doctest: +SKIP

`World.step` releases the GIL; positions, velocities and observations come
back as numpy arrays. Importing the package registers the Gymnasium
environments (see `airtens.envs`).
"""

from airtens._airtens import SAMPLE_FIELDS, AngleHold, Design, FrozenError, World

__all__ = ["AngleHold", "Design", "FrozenError", "SAMPLE_FIELDS", "World"]

from airtens import envs  # noqa: E402,F401  (registers the environments)
