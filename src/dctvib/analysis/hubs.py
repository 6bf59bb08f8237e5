"""Where a system's synchronizers sit: the hub DOFs the linear analyses report on.

The paper's forced response is "at the synchronizer", its element 4. A driveline names
its synchronizers in its roles (:class:`dctvib.model.SynchronizerRole`, each with its
``hub`` node); an assembled system carries their hubs in ``meta["synchronizer_hubs"]``
(a powertrain of any driveline puts them there), else the paper's hub node.
"""

from __future__ import annotations

from ..errors import ModelError
from ..presets.names import SYNCHRONIZER

__all__ = ["HUBS_META", "synchronizer_hubs", "synchronizer_hub"]

#: The key of an assembled system's ``meta`` naming its synchronizer hubs (DOF names).
HUBS_META = "synchronizer_hubs"


def synchronizer_hubs(system) -> tuple[str, ...]:
    """The synchronizer hub DOFs of ``system`` (an AssembledSystem or a result with its
    ``meta`` and ``dofs``): ``meta["synchronizer_hubs"]``, else the paper's
    ``synchronizer`` when it is a DOF, else none."""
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
        raise ModelError("the driveline names no synchronizer hub: give the degree of "
                         f"freedom ({', '.join(system.dofs)})", field="dof", value=None)
    return hubs[0]

