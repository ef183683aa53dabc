"""Irregular long-crested waves of a JONSWAP spectrum from a piston or a flap: the sum of N
first-order components, X(tau) = sum_i (a_i / (H/S)(k_i h)) sin(w_i tau + phi_i), each of amplitude
a_i = sqrt(2 S(f_i) df) of the spectrum (Hasselmann et al. 1973, Dtsch. Hydrogr. Z. A8(12), in
Goda's (1988) parametrisation by H_s and T_p, Goda 2000, Random Seas and Design of Maritime
Structures, chapter 2) and a random phase, made into a stroke by Biesel's transfer function
(Dean & Dalrymple 1991, section 6.2) at the component's k_i from the dispersion relation. The
amplitudes are scaled so that the components' m0 = sum a_i^2 / 2 is H_s^2 / 16: Goda's
normalisation beta_J is fitted to the significant height of the zero-crossing waves, H_1/3, and
gives an m0 7 % above H_s^2 / 16 at gamma = 3.3 (sphfw_std.theory.waves.jonswap_spectrum). The seed fixes
the phases, so a run is repeatable. The ramp takes the paddle from rest: the sum does not start
at zero.
"""
from __future__ import annotations

import numpy as np
from pydantic import Field

from sphfw_std.theory import waves

from ._paddle import PaddleParameters, WaveMaker


class JonswapWavesParameters(PaddleParameters):
    significant_height: float = Field(gt=0, json_schema_extra={"unit": "m"},
                                      description="significant wave height H_s = H_m0 = 4 sqrt(m0) (m)")
    peak_period: float = Field(gt=0, json_schema_extra={"unit": "s"}, description="peak period T_p (s)")
    gamma: float = Field(3.3, ge=1, le=10, json_schema_extra={"unit": "1"}, description="peak enhancement factor")
    components: int = Field(128, ge=4, le=4096, json_schema_extra={"unit": "1"},
                            description="number of wave components (equal frequency steps)")
    seed: int = Field(0, ge=0, json_schema_extra={"unit": "1"}, description="seed of the random phases")


class JonswapWaves(WaveMaker):
    __doc__ = __doc__
    Parameters = JonswapWavesParameters

    def prepare(self, dimension: int, gravity: np.ndarray) -> None:
        super().prepare(dimension, gravity)
        p = self.params
        spectrum = waves.jonswap_components(p.significant_height, p.peak_period, p.gamma,  # type: ignore[attr-defined]
                                            components=p.components, seed=p.seed)  # type: ignore[attr-defined]
        frequencies, amplitudes, self.phases = spectrum
        self.amplitudes = amplitudes * p.significant_height / (4.0 * np.sqrt(0.5 * np.sum(amplitudes**2)))  # type: ignore[attr-defined]
        self.omegas = 2.0 * np.pi * np.asarray(frequencies)
        self.wavenumbers = np.asarray(waves.wavenumber(self.omegas, p.depth, g=self.gravity))  # type: ignore[attr-defined]
        self.strokes = self.amplitudes / self.transfer(self.wavenumbers * p.depth)  # type: ignore[attr-defined]

    def stroke(self, tau: float) -> tuple[float, float, float]:
        phase = self.omegas * tau + self.phases
        s, c = np.sin(phase), np.cos(phase)
        return (float(self.strokes @ s), float((self.strokes * self.omegas) @ c),
                float(-(self.strokes * self.omegas**2) @ s))

    def target_elevation(self, x: float, t: np.ndarray) -> np.ndarray:
        """The first-order free surface the paddle makes at a distance x from its rest position,
        eta = sum_i a_i cos(w_i tau + phi_i - k_i x), tau = t - start: a stroke (S/2) sin(w tau)
        makes (H/2) cos(k x - w tau) (Dean & Dalrymple 1991, section 6.2, for piston and flap).
        Without the ramp, and without the paddle's evanescent modes, which die out within about
        a depth of it: for comparing gauges once the ramp's waves have passed them."""
        tau = np.asarray(t, dtype=float)[:, None] - self.params.start  # type: ignore[attr-defined]
        return np.cos(self.omegas * tau + self.phases - self.wavenumbers * x) @ self.amplitudes
