"""Regular waves from a piston or a flap: the paddle's displacement at the still-water level is
X(tau) = (S/2) sin(w tau), with the stroke S = H / (H/S)(kh) of Biesel's (1951) first-order
transfer function (Dean & Dalrymple 1991, Water Wave Mechanics for Engineers and Scientists,
section 6.2: piston H/S = 2 sinh^2 kh / (sinh kh cosh kh + kh), flap hinged at the bed
H/S = 4 (sinh kh / kh)(kh sinh kh - cosh kh + 1) / (sinh 2kh + 2kh)) and k from the dispersion
relation w^2 = g k tanh kh. ``order: 2`` (a piston) adds Madsen's (1971) second harmonic,
X += A2 sin(2 w tau), A2 = (H^2 / 32 h)(3 cosh kh / sinh^3 kh - 2 / m1), m1 = H/S, which makes
the second-order Stokes wave without the free second harmonic a first-order paddle sheds
(Madsen 1971, J. Geophys. Res. 76, 8672-8683; as in DualSPHysics, Altomare et al. 2017, Coastal
Eng. 127, eq 9). The paddle starts from rest through a ramp of ``ramp`` seconds.
"""
from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from sphfw.sdk import ConfigError
from sphfw_std.theory import waves

from ._paddle import PaddleParameters, WaveMaker


class RegularWavesParameters(PaddleParameters):
    height: float = Field(gt=0, json_schema_extra={"unit": "m"}, description="target wave height H (m)")
    period: float = Field(gt=0, json_schema_extra={"unit": "s"}, description="wave period T (s)")
    order: Literal[1, 2] = Field(1, json_schema_extra={"unit": "1"},
                                 description="1: Biesel's first-order paddle; 2: with Madsen's second harmonic "
                                             "(piston only)")


class RegularWaves(WaveMaker):
    __doc__ = __doc__
    Parameters = RegularWavesParameters

    def prepare(self, dimension: int, gravity: np.ndarray) -> None:
        super().prepare(dimension, gravity)
        p = self.params
        if p.order == 2 and p.paddle != "piston":  # type: ignore[attr-defined]
            raise ConfigError("order: the second-order paddle motion (Madsen 1971) is a piston's")
        self.omega = 2.0 * np.pi / p.period  # type: ignore[attr-defined]
        self.kh = float(waves.wavenumber(self.omega, p.depth, g=self.gravity)) * p.depth  # type: ignore[attr-defined]
        self.half_stroke = 0.5 * p.height / float(self.transfer(self.kh))  # type: ignore[attr-defined]
        self.second = (waves.piston_second_order_amplitude(p.height, p.period, p.depth, g=self.gravity)  # type: ignore[attr-defined]
                       if p.order == 2 else 0.0)  # type: ignore[attr-defined]

    def stroke(self, tau: float) -> tuple[float, float, float]:
        w = self.omega
        s1, c1, s2, c2 = np.sin(w * tau), np.cos(w * tau), np.sin(2 * w * tau), np.cos(2 * w * tau)
        a1, a2 = self.half_stroke, self.second
        return (a1 * s1 + a2 * s2, w * (a1 * c1 + 2 * a2 * c2), -w * w * (a1 * s1 + 4 * a2 * s2))
