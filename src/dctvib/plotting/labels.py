"""The names figures give a powertrain in their titles."""

from __future__ import annotations

__all__ = ["model_label"]


def model_label(model) -> str:
    """``"single lay-shaft"`` / ``"dual lay-shaft"`` for the paper's two models, else the
    name as given (a driveline's name or label, never called a lay-shaft)."""
    from ..driveline import PAPER_MODELS

    model = str(model or "")
    return f"{model} lay-shaft" if model in PAPER_MODELS else model
