"""What the wave makers share: the paddle's displacement at the still-water level turned into a
pose (a piston translates, a flap hinged at the bed turns), the ramp that starts it from rest,
and the checks of the scene a wave maker needs.

The waves run along +x, the first axis; the vertical is the last axis, against gravity.
"""
from __future__ import annotations

from collections.abc import Callable
from typing import Literal

import numpy as np
from pydantic import Field

from sphfw.sdk import ConfigError, Parameters, RigidPose, WallMotionPlugin
from sphfw_std.theory import waves

Paddle = Literal["piston", "flap"]
Stroke = Callable[[float], tuple[float, float, float]]
"""tau -> (X, X', X''): the paddle's displacement at the still-water level and its rates."""


class PaddleParameters(Parameters):
    paddle: Paddle = Field("piston", json_schema_extra={"unit": "-"},
                           description="piston: the wall translates along x; flap: it turns about the hinge")
    depth: float = Field(gt=0, json_schema_extra={"unit": "m"}, description="still-water depth h at the paddle (m)")
    hinge: list[float] | None = Field(
        None, json_schema_extra={"unit": "m"},
        description="flap: the point it turns about (m), on the bed, h below the still-water level")
    ramp: float = Field(2.0, ge=0, json_schema_extra={"unit": "s"},
                        description="duration of the ramp that starts the paddle from rest (s): its stroke "
                                    "grows as (1 - cos(pi tau / ramp)) / 2")
    start: float = Field(0.0, ge=0, json_schema_extra={"unit": "s"},
                         description="time the paddle starts (s); at rest before")


class WaveMaker(WallMotionPlugin):
    """A paddle whose displacement at the still-water level X(tau), tau = t - start, a subclass
    gives (:meth:`stroke`), and whose transfer function (Biesel 1951) it uses to find it."""

    def prepare(self, dimension: int, gravity: np.ndarray) -> None:
        super().prepare(dimension, gravity)
        p = self.params
        if dimension < 2:
            raise ConfigError("name: a wave maker needs a vertical axis: scene.dimension 2 or 3")
        vertical = np.zeros(dimension)
        vertical[-1] = -1.0
        g = float(np.linalg.norm(gravity))
        if g == 0.0 or not np.allclose(gravity, g * vertical):
            raise ConfigError("name: a wave maker needs scene.gravity along the last (vertical) axis, downwards")
        self.gravity = g
        if p.paddle == "flap":  # type: ignore[attr-defined]
            if p.hinge is None or len(p.hinge) != dimension:  # type: ignore[attr-defined]
                raise ConfigError(f"hinge: a flap needs its hinge point ({dimension} components)")
        elif p.hinge is not None:  # type: ignore[attr-defined]
            raise ConfigError("hinge: applies to a flap")

    def transfer(self, kh: np.ndarray | float) -> np.ndarray | float:
        """Wave height over stroke H/S of the paddle at relative depth kh (Biesel 1951)."""
        if self.params.paddle == "flap":  # type: ignore[attr-defined]
            return waves.flap_transfer(kh)
        return waves.piston_transfer(kh)

    def stroke(self, tau: float) -> tuple[float, float, float]:
        """(X, X', X'') before the ramp, tau >= 0 after the start."""
        raise NotImplementedError

    def pose(self, t: float) -> RigidPose:
        tau = t - self.params.start  # type: ignore[attr-defined]
        x, dx, ddx = ramped(self.stroke, self.params.ramp, tau) if tau > 0 else (0.0, 0.0, 0.0)  # type: ignore[attr-defined]
        if self.params.paddle == "piston":  # type: ignore[attr-defined]
            along = np.zeros(self.dimension)
            along[0] = 1.0
            return RigidPose.translation(x * along, dx * along, ddx * along)
        return flap_pose(np.asarray(self.params.hinge, dtype=float), self.params.depth, x, dx, ddx)  # type: ignore[attr-defined]


def ramped(stroke: Stroke, duration: float, tau: float) -> tuple[float, float, float]:
    """The stroke times the ramp r(tau) = (1 - cos(pi tau / duration)) / 2 (1 after it), with the
    product rule's rates: the paddle starts from rest with a continuous velocity."""
    x, dx, ddx = stroke(tau)
    if tau >= duration:
        return x, dx, ddx
    a = np.pi / duration
    r, dr, ddr = 0.5 * (1.0 - np.cos(a * tau)), 0.5 * a * np.sin(a * tau), 0.5 * a * a * np.cos(a * tau)
    return r * x, r * dx + dr * x, r * ddx + 2.0 * dr * dx + ddr * x


def flap_pose(hinge: np.ndarray, depth: float, x: float, dx: float, ddx: float) -> RigidPose:
    """A flap turned about ``hinge`` so that its face moves by X at the height h above the hinge:
    theta = atan(X / h), towards +x, in the plane of the first and last axes."""
    u, du, ddu = x / depth, dx / depth, ddx / depth
    theta = np.arctan(u)
    dtheta = du / (1.0 + u * u)
    ddtheta = ddu / (1.0 + u * u) - 2.0 * u * du * du / (1.0 + u * u) ** 2
    dim = len(hinge)
    rotation, generator = np.eye(dim), np.zeros((dim, dim))
    rotation[0, 0] = rotation[-1, -1] = np.cos(theta)
    rotation[0, -1], rotation[-1, 0] = np.sin(theta), -np.sin(theta)
    generator[0, -1], generator[-1, 0] = 1.0, -1.0
    zero = np.zeros(dim)
    return RigidPose(hinge, zero, zero, zero, rotation, dtheta * generator, ddtheta * generator)
