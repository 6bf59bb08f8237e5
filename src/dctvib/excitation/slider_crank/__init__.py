"""Engine torque from the engine itself: slider-crank kinematics, cylinder pressure
(single-zone Wiebe cycle or a measured trace), firing order and angles, reciprocating
inertia, per-cylinder variation and misfire, and the complex order spectrum at any
speed and load (batched). :meth:`PhysicalEngine.engine_model` turns an operating point
into the :class:`~dctvib.excitation.EngineModel` every analysis takes.
"""

from .firing import Firing, tdc_angles_deg
from .geometry import CylinderGeometry
from .physical import MAX_ORDER, PhysicalEngine
from .pressure import LoadControl, SingleZonePressure, TracePressure, WiebeCombustion
from .spectrum import CrankTorque, OrderSpectrum, SpectrumBatch

__all__ = ["Firing", "tdc_angles_deg", "CylinderGeometry", "MAX_ORDER", "PhysicalEngine",
           "LoadControl", "SingleZonePressure", "TracePressure", "WiebeCombustion",
           "CrankTorque", "OrderSpectrum", "SpectrumBatch"]
