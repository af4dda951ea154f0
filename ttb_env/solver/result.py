"""Time histories of a coupled run (:class:`TrainResult`)."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class TrainResult:
    """Time histories of a coupled run (SI)."""

    time_s: np.ndarray
    head_x_m: np.ndarray
    speed_m_s: np.ndarray
    Q: np.ndarray                 # (n_t, n_ws, 2) vertical wheel-rail force on the rail
    Y: np.ndarray                 # (n_t, n_ws, 2) lateral force on the rail, outward +
    Q0: np.ndarray                # (n_ws,)
    carbody_acc: np.ndarray       # (n_t, n_c, 2, 2): points above bogies, (lat, vert)
    wheelset_lateral: np.ndarray  # (n_t, n_ws) relative to the track centre
    ws_offsets: np.ndarray
    sensor_names: tuple[str, ...]
    sensor_disp: np.ndarray       # (n_t, n_s, 3)
    sensor_acc: np.ndarray
    impact_N: np.ndarray
    solver: str
    max_iterations: int
    max_force_residual_N: float
    bridge_length_m: float
    derailment: dict | None = None
    unconverged_steps: int = 0
    tangent_updates: int = 0
    halved_steps: int = 0
    carbody_offsets: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    """(n_c, 2) car-body acceleration points (above the bogie centres) behind the head, m."""
    ws_coach: np.ndarray = field(default_factory=lambda: np.zeros(0, int))
    """(n_ws,) index of the coach each wheelset belongs to."""
    wall_time_s: float = 0.0
    """Wall time of the stepping alone (s)."""

    @property
    def wheel_x(self) -> np.ndarray:
        """(n_t, n_ws) position of each wheelset along the line."""
        return self.head_x_m[:, None] + self.ws_offsets[None, :]

    @property
    def carbody_point_x(self) -> np.ndarray:
        """(n_t, n_c, 2) position of each car-body acceleration point along the line."""
        return self.head_x_m[:, None, None] + self.carbody_offsets[None]

    def on_bridge(self, margin_m: float = 0.0) -> np.ndarray:
        """(n_t, n_ws) True while a wheelset is on the bridge, or within ``margin_m`` of
        either end."""
        x = self.wheel_x
        return (x >= -margin_m) & (x <= self.bridge_length_m + margin_m)

    def carbody_on_bridge(self, margin_m: float = 0.0) -> np.ndarray:
        """(n_t, n_c, 2) True while a car-body acceleration point is over the bridge (or
        within ``margin_m`` of either end)."""
        x = self.carbody_point_x
        return (x >= -margin_m) & (x <= self.bridge_length_m + margin_m)

    def lateral_axle_force(self) -> np.ndarray:
        """(n_t, n_ws) sum of the lateral forces on the two rails, track axes (N)."""
        return self.Y[:, :, 0] - self.Y[:, :, 1]
