"""Design sweeps beyond the paper: thousands of designs, batched, optionally distributed."""

from .evaluate import ChunkSpec, evaluate_chunk
from .result import SweepResult
from .run import design_sweep
from .space import DesignSpace, Dimension, Sampling, Scale

__all__ = ["ChunkSpec", "evaluate_chunk", "SweepResult", "design_sweep", "DesignSpace",
           "Dimension", "Sampling", "Scale"]
