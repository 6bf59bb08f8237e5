"""Phases of a synchronizer engagement (kernel codes) and the paper's steps 1-6.

Walker & Zhang (2014), "Synchronizer Mechanism Background": step 1 initial displacement,
step 2 speed synchronization, step 3 ring unblocking, step 4 second displacement,
step 5 hub indexing, step 6 engaged. The kernel resolves them more finely:
"""

from __future__ import annotations

from enum import IntEnum

__all__ = ["Phase", "STEP_OF_PHASE", "STEP_NAMES"]


class Phase(IntEnum):
    """Kernel phase codes."""

    NEUTRAL = 0        #: detent holds the sleeve until the force breaks through (step 1)
    FIRST = 1          #: sleeve and thrust pieces carry the ring to the cone (step 1)
    AT_STOP = 2        #: ring on its index stop, sleeve stalled on the chamfers (step 2)
    ON_CHAMFER = 3     #: sleeve sliding on the ring chamfers, turning the ring (step 3)
    SWING = 4          #: ring free between its chamfers, cone unloaded (step 3)
    FREE_FLY = 5       #: sleeve past the ring, flying to the dog teeth (step 4)
    INDEXING = 6       #: sleeve on the dog chamfers turning the gear (step 5)
    ENGAGING = 7       #: dogs in mesh, sleeve travelling to its end stop (step 6)
    COMPLETE = 8       #: end stop reached (step 6)
    BUTTING = 9        #: sleeve held on the dog tips, the gear turning under it (step 5)


STEP_NAMES = {1: "initial_displacement", 2: "speed_synchronization", 3: "ring_unblocking",
              4: "second_displacement", 5: "hub_indexing", 6: "engaged"}

STEP_OF_PHASE = {Phase.NEUTRAL: 1, Phase.FIRST: 1, Phase.AT_STOP: 2, Phase.ON_CHAMFER: 3,
                 Phase.SWING: 3, Phase.FREE_FLY: 4, Phase.INDEXING: 5, Phase.ENGAGING: 6,
                 Phase.COMPLETE: 6, Phase.BUTTING: 5}
