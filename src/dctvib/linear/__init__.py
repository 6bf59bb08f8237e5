"""Layer 4: analyses returning typed result objects."""

from .modal import ModalResult, UndampedModalResult, modal_analysis, undamped_modes

__all__ = ["ModalResult", "UndampedModalResult", "modal_analysis", "undamped_modes"]
