"""The one compiled explicit Runge-Kutta stepper (DOP853) that the time-domain analyses
share: transient (:mod:`..transient.kernel`), engagement (:mod:`..engagement.kernel`) and
rattle (:mod:`..rattle.kernel`) each bring their right-hand side and keep their own event
handling and outputs (:mod:`.dop853`, coefficients in :mod:`.tableau`); events are
located on the dense output by :mod:`.events`."""

from .dop853 import STATUS_TEXT, Stepper, dense_eval, make_stepper
from .events import fires, make_locator

__all__ = ["STATUS_TEXT", "Stepper", "dense_eval", "make_stepper", "fires", "make_locator"]
