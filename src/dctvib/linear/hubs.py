"""Where a system's synchronizers sit: the hub DOFs the linear analyses report on.

The paper's forced response is "at the synchronizer", its element 4. A driveline names
its synchronizers in its roles (:class:`dctvib.model.SynchronizerRole`, each with its
``hub`` node): a powertrain gives them from its roles; an assembled system carries them
in ``meta["synchronizer_hubs"]``, else the paper's hub node is taken.
"""

from __future__ import annotations

from ..errors import ModelError
from ..presets.names import SYNCHRONIZER

__all__ = ["HUBS_META", "synchronizer_hubs", "synchronizer_hub"]

#: The key of an assembled system's ``meta`` naming its synchronizer hubs (DOF names).
HUBS_META = "synchronizer_hubs"


def synchronizer_hubs(system) -> tuple[str, ...]:
    """The synchronizer hub DOFs of ``system``: a powertrain's (``.roles`` and
    ``.system``) synchronizer roles' hubs; of an AssembledSystem or a result with its
    ``meta`` and ``dofs``, ``meta["synchronizer_hubs"]``, else the paper's
    ``synchronizer`` when it is a DOF, else none."""
    roles = getattr(system, "roles", None)
    if roles is not None and hasattr(system, "system"):
        dofs = system.system.dofs
        return tuple(s.hub for s in roles.synchronizers if s.hub in dofs)
    hubs = system.meta.get(HUBS_META)
    if hubs:
        return tuple(h for h in hubs if h in system.dofs)
    return (SYNCHRONIZER,) if SYNCHRONIZER in system.dofs else ()


def synchronizer_hub(system, dof: str | None = None) -> str:
    """``dof``, or (None) the first synchronizer hub of ``system``.

    Raises
    ------
    ModelError
        If ``dof`` is None and the system names no synchronizer hub.
    """
    if dof is not None:
        return dof
    hubs = synchronizer_hubs(system)
    if not hubs:
        dofs = getattr(system, "dofs", None) or system.system.dofs
        raise ModelError("the driveline names no synchronizer hub: give the degree of "
                         f"freedom ({', '.join(dofs)})", field="dof", value=None)
    return hubs[0]

