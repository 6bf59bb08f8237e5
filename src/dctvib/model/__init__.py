"""Layer 1: torsional network components and their assembly into J, C, K (Eq. 14)."""

from .assembly import AssembledSystem, assemble
from .components import Coupling, GearMesh, Inertia, TorqueInput
from .network import TorsionalNetwork

__all__ = ["AssembledSystem", "assemble", "Coupling", "GearMesh", "Inertia", "TorqueInput",
           "TorsionalNetwork"]
