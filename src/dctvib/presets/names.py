"""Degree-of-freedom names of the paper's powertrains and their element numbers."""

from __future__ import annotations

from ..driveline.powertrain import Transmission

__all__ = ["Transmission", "DOF_LABELS", "ENGINE", "CLUTCH", "GEAR", "SYNCHRONIZER",
           "FINAL_DRIVE", "VEHICLE", "ENGINE_INPUT", "ROAD_LOAD_INPUT"]


ENGINE, CLUTCH, GEAR, SYNCHRONIZER, FINAL_DRIVE, VEHICLE = (
    "engine", "clutch", "gear", "synchronizer", "final_drive", "vehicle")

#: DOF name -> the paper's element number.
DOF_LABELS = {ENGINE: "1", CLUTCH: "2", GEAR: "3B", SYNCHRONIZER: "4", FINAL_DRIVE: "5B",
              VEHICLE: "6"}

#: Input names: engine torque T_E (N m) on element 1; road load -T_V (N m) on element 6.
ENGINE_INPUT = "engine"
ROAD_LOAD_INPUT = "road_load"
