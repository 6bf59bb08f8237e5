"""The synchronizer mechanism beside the torsional network: its parameter sets, the
closed-form cone and index mechanics, and the actuator force.

The engagement dynamics that couple the mechanism to a powertrain live in
:mod:`dctvib.timedomain.engagement`.
"""

from .actuator import ActuatorForce, from_csv, ramp, step, table
from .mechanics import (
    cone_area,
    cone_torque_per_force,
    index_torque_per_force,
    lock_ratio,
    sync_time_closed_form,
    sync_work_closed_form,
)
from .parameters import (
    DEFAULT_SYNCHRONIZER,
    SYNCHRONIZER_KEYS,
    SynchronizerParameters,
    load_synchronizer,
    shipped_synchronizers,
)

__all__ = ["ActuatorForce", "from_csv", "ramp", "step", "table", "cone_area",
           "cone_torque_per_force", "index_torque_per_force", "lock_ratio",
           "sync_time_closed_form", "sync_work_closed_form", "DEFAULT_SYNCHRONIZER",
           "SYNCHRONIZER_KEYS", "SynchronizerParameters", "load_synchronizer",
           "shipped_synchronizers"]
