"""Water-wave theory for wave flumes: the linear dispersion relation, the piston and flap
wave-makers' transfer functions and Madsen's second-order piston motion, the Stokes
second-order surface, a JONSWAP sea and its components, the two-gauge separation of incident
and reflected waves, zero-crossing heights and periods of a gauge record, and EurOtop's mean
overtopping discharges.

Units are SI throughout: metres, seconds, radians; frequencies ``f`` in Hz, angular
frequencies ``omega`` in rad/s. Waves made by the paddle travel towards +x. Functions of a
frequency or of kh take floats or numpy arrays and give back the same kind.
"""
from __future__ import annotations

from dataclasses import dataclass
from itertools import pairwise
from typing import NamedTuple

import numpy as np

from .measures import STANDARD_GRAVITY

Real = float | np.ndarray
"""A float or an array of them; functions return a float when every argument is one."""


def _like(value: np.ndarray, *inputs: object) -> Real:
    # Scalars in, a Python float out, so that reports can format the result directly.
    return float(value) if all(np.ndim(x) == 0 for x in inputs) else value


# -- dispersion ---------------------------------------------------------------------------

def wavenumber(omega: Real, depth: float, g: float = STANDARD_GRAVITY) -> Real:
    """The wavenumber k of a linear wave of angular frequency ``omega`` in water of ``depth``:
    the root of omega^2 = g k tanh(k h) (Airy 1845; Dean & Dalrymple 1991, Water Wave
    Mechanics for Engineers and Scientists, chapter 4). The explicit approximation of Fenton &
    McKee (1990, "On calculating the lengths of water waves", Coastal Eng. 14),
    kh = k0h / tanh(k0h^(3/4))^(2/3) with k0 = omega^2 / g, within 1.7 % everywhere, starts
    Newton's method on y tanh y = k0h, which reaches a relative 1e-12 in three or four steps.
    The sign of ``omega`` is ignored; omega = 0 gives k = 0."""
    k0h = np.square(np.asarray(omega, dtype=float)) * depth / g
    y = _fenton_mckee(k0h)
    for _ in range(50):
        step = _newton_step(y, k0h)
        y = y - step
        if np.all(np.abs(step) <= 1e-13 * np.maximum(y, 1e-300)):
            break
    return _like(y / depth, omega)


def _fenton_mckee(k0h: np.ndarray) -> np.ndarray:
    with np.errstate(divide="ignore", invalid="ignore"):
        start = k0h / np.tanh(k0h ** 0.75) ** (2.0 / 3.0)
    return np.where(k0h > 0.0, start, 0.0)


def _newton_step(y: np.ndarray, k0h: np.ndarray) -> np.ndarray:
    tanh = np.tanh(y)
    slope = tanh + y * (1.0 - tanh * tanh)
    # At y = 0 (omega = 0) the residual and the slope both vanish: stay at the root.
    return np.where(slope > 0.0, (y * tanh - k0h) / np.where(slope > 0.0, slope, 1.0), 0.0)


def wavelength(period: Real, depth: float, g: float = STANDARD_GRAVITY) -> Real:
    """The linear wavelength L = 2 pi / k of waves of ``period`` T in water of ``depth``
    (the dispersion relation of :func:`wavenumber`)."""
    return _like(2.0 * np.pi / np.asarray(wavenumber(2.0 * np.pi / np.asarray(period, dtype=float), depth, g)),
                 period)


# -- wave-makers --------------------------------------------------------------------------

def _two_x_over_sinh_two_x(x: np.ndarray) -> np.ndarray:
    # 2x / sinh 2x written with exp(-2x), so that deep water (kh of hundreds) cannot overflow.
    e = np.exp(-2.0 * x)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = 4.0 * x * e / -np.expm1(-4.0 * x)
    return np.where(x > 1e-8, ratio, 1.0)


def piston_transfer(kh: Real) -> Real:
    """Wave height over paddle stroke, H/S, of a piston wave-maker in the far field (Biesel &
    Suquet 1951; Dean & Dalrymple 1991, section 6.2):
    H/S = 2 sinh^2 kh / (sinh kh cosh kh + kh), evaluated as 2 tanh kh / (1 + 2kh / sinh 2kh).
    It tends to kh in shallow water and to 2 in deep water. S is the peak-to-peak stroke."""
    x = np.asarray(kh, dtype=float)
    return _like(2.0 * np.tanh(x) / (1.0 + _two_x_over_sinh_two_x(x)), kh)


def flap_transfer(kh: Real) -> Real:
    """Wave height over stroke at the still-water level, H/S, of a flap hinged at the bed
    (Biesel & Suquet 1951; Dean & Dalrymple 1991, section 6.2):
    H/S = 4 (sinh kh / kh) (kh sinh kh - cosh kh + 1) / (sinh 2kh + 2kh), evaluated as
    2 (tanh kh - (1 - sech kh) / kh) / (1 + 2kh / sinh 2kh). It tends to kh/2 in shallow water
    and to 2 in deep water."""
    x = np.asarray(kh, dtype=float)
    e = np.exp(-x)
    # 1 - sech x = (1 - e^-x)^2 / (1 + e^-2x): no cancellation for small x, no overflow for large.
    one_minus_sech = np.square(np.expm1(-x)) / (1.0 + e * e)
    with np.errstate(divide="ignore", invalid="ignore"):
        bracket = np.where(x > 0.0, np.tanh(x) - one_minus_sech / np.where(x > 0.0, x, 1.0), 0.0)
    return _like(2.0 * bracket / (1.0 + _two_x_over_sinh_two_x(x)), kh)


def piston_second_order_amplitude(height: Real, period: Real, depth: float,
                                  g: float = STANDARD_GRAVITY) -> Real:
    """The amplitude A2 (m) of the second-harmonic paddle motion with which a piston makes a
    regular second-order Stokes wave of ``height`` H and ``period`` T without the spurious free
    second harmonic that a purely sinusoidal stroke sheds (Madsen 1971, "On the generation of
    long waves", J. Geophys. Res. 76; in the form of the DualSPHysics documentation,
    wiki section 3.9.2, eqs 47-49, and of Altomare et al. 2017, Coastal Eng. 127):

        X(t) = (S/2) sin(omega t) + A2 sin(2 omega t),   S = H / m1,  m1 = piston_transfer(kh),
        A2 = (H^2 / (32 h)) (3 cosh kh / sinh^3 kh - 2 / m1).

    With this sign convention the wave at the paddle is eta = (H/2) cos(omega t) + ...: the
    paddle moves forward fastest under the crest. The first term makes the depth-integrated
    flux of the Stokes wave's bound second harmonic (its potential's flux is
    (3/16) H^2 omega cosh kh / sinh^3 kh); the second undoes the flux the first-order motion
    carries because the paddle sits at X(t) rather than x = 0 (X1 dQ1/dx with Q1 = c eta1),
    both spread uniformly over the depth as in Madsen's long-wave argument. Madsen limited it
    to H L^2 / h^3 < 8 pi^2 / 3 (Ursell number below about 26), as DualSPHysics warns."""
    h = depth
    kh = np.asarray(wavenumber(2.0 * np.pi / np.asarray(period, dtype=float), h, g)) * h
    m1 = np.asarray(piston_transfer(kh))
    tanh, sinh = np.tanh(kh), np.sinh(kh)
    bound = 3.0 / (tanh * sinh * sinh)  # 3 cosh kh / sinh^3 kh
    return _like(np.square(height) / (32.0 * h) * (bound - 2.0 / m1), height, period)


# -- Stokes second order ------------------------------------------------------------------

def stokes_second_order_elevation(x: Real, t: Real, height: float, period: float, depth: float,
                                  g: float = STANDARD_GRAVITY) -> Real:
    """The free surface of a regular Stokes second-order wave travelling towards +x (Stokes
    1847; Dean & Dalrymple 1991, chapter 11, Stokes second-order theory):

        eta = (H/2) cos(theta) + (pi H^2 / (8 L)) cosh kh (2 + cosh 2kh) / sinh^3 kh cos(2 theta),

    theta = kx - omega t, k and L from the linear dispersion relation (no second-order change
    of the celerity at this order). The coefficient is evaluated as (3 - tanh^2 kh) / tanh^3 kh,
    the same function, which tends to 2 in deep water. The crest rises and the trough flattens
    by the same amount, so the crest-to-trough height stays H."""
    k = wavenumber(2.0 * np.pi / period, depth, g)
    tanh = np.tanh(k * depth)
    second = k * height * height / 16.0 * (3.0 - tanh * tanh) / tanh ** 3  # pi H^2 / (8 L) * ...
    theta = k * np.asarray(x, dtype=float) - 2.0 * np.pi / period * np.asarray(t, dtype=float)
    return _like(0.5 * height * np.cos(theta) + second * np.cos(2.0 * theta), x, t)


# -- JONSWAP ------------------------------------------------------------------------------

def jonswap_spectrum(f: Real, hs: float, tp: float, gamma: float = 3.3) -> Real:
    """The JONSWAP frequency spectrum S(f) (m^2/Hz) of significant height ``hs`` and peak
    period ``tp`` in Goda's parameterisation (Goda 1988, "Statistical variability of sea state
    parameters as a function of wave spectrum", Coastal Eng. in Japan 31; Goda 2010, Random
    Seas and Design of Maritime Structures, 3rd ed., chapter 2):

        S(f) = beta_J hs^2 tp^-4 f^-5 exp(-1.25 (tp f)^-4) gamma^exp(-(tp f - 1)^2 / (2 sigma^2)),
        beta_J = 0.0624 / (0.230 + 0.0336 gamma - 0.185 / (1.9 + gamma)) (1.094 - 0.01915 ln gamma),

    sigma = 0.07 at and below the peak frequency 1/tp, 0.09 above; f <= 0 gives 0. As
    published the spectrum has m0 = (1.094 - 0.01915 ln gamma) hs^2 / 16, to 0.5 % for
    1 <= gamma <= 7 (the first factor of beta_J alone gives hs^2 / 16), so Hm0 = 4 sqrt(m0) is
    1.035 hs for gamma = 3.3: Goda's hs is the zero-crossing H_1/3, which a sea of finite
    bandwidth has below Hm0 (our reading of the second factor). For a sea of given Hm0 pass
    hs = Hm0 / sqrt(1.094 - 0.01915 ln gamma)."""
    fa = np.asarray(f, dtype=float)
    x = tp * np.where(fa > 0.0, fa, 1.0)  # f / fp; f <= 0 is masked out below
    # In x, beta hs^2 tp^-4 f^-5 = beta hs^2 tp x^-5.
    sigma = np.where(x <= 1.0, 0.07, 0.09)
    shape = x ** -5 * np.exp(-1.25 * x ** -4) * gamma ** np.exp(-np.square(x - 1.0) / (2.0 * sigma * sigma))
    return _like(np.where(fa > 0.0, _goda_beta(gamma) * hs * hs * tp * shape, 0.0), f)


def _goda_beta(gamma: float) -> float:
    return 0.0624 / (0.230 + 0.0336 * gamma - 0.185 / (1.9 + gamma)) * (1.094 - 0.01915 * np.log(gamma))


class WaveComponents(NamedTuple):
    """Linear components of a random sea: eta(x=0, t) = sum a_i cos(2 pi f_i t + phase_i)."""

    frequencies: np.ndarray
    amplitudes: np.ndarray
    phases: np.ndarray


def jonswap_components(hs: float, tp: float, gamma: float = 3.3, components: int = 200,
                       f_min_factor: float = 0.5, f_max_factor: float = 3.0, seed: int = 0
                       ) -> WaveComponents:
    """A JONSWAP sea (:func:`jonswap_spectrum`) as ``components`` linear waves: the band from
    ``f_min_factor`` to ``f_max_factor`` times the peak frequency 1/tp split into equal widths
    df, each component at its band's centre with a_i = sqrt(2 S(f_i) df) (the deterministic
    amplitude, random-phase method, e.g. the DualSPHysics documentation, section 3.9.3, after
    Liu & Frigaard 2001) and a phase drawn uniformly in [0, 2 pi) from numpy's
    ``default_rng(seed)``. The sum of a_i^2 / 2 is the midpoint rule for m0 over the band, which
    with the defaults holds 99.0 % of the spectrum's energy for gamma = 3.3 (98.5 % for
    gamma = 1; the tails below 0.5 fp and above 3 fp hold the rest). Equal widths repeat the
    wave groups: with the defaults the components are odd multiples of df/2, so the elevation
    repeats after 2/df = 160 tp; a longer record needs more components."""
    fp = 1.0 / tp
    df = (f_max_factor - f_min_factor) * fp / components
    f = f_min_factor * fp + (np.arange(components) + 0.5) * df
    amplitudes = np.sqrt(2.0 * np.asarray(jonswap_spectrum(f, hs, tp, gamma)) * df)
    phases = np.random.default_rng(seed).uniform(0.0, 2.0 * np.pi, components)
    return WaveComponents(f, amplitudes, phases)


# -- incident and reflected waves ---------------------------------------------------------

@dataclass(frozen=True)
class ReflectionAnalysis:
    """The result of :func:`separate_incident_reflected`. The amplitude spectra are per FFT
    bin, normalised so that sum(a^2) / 2 over the bins is the variance they carry; the energies
    are those sums (m^2) over the resolved bins of the band."""

    frequencies: np.ndarray
    incident_amplitudes: np.ndarray
    reflected_amplitudes: np.ndarray
    incident_energy: float
    reflected_energy: float
    reflection_coefficient: float

    @property
    def incident_amplitude(self) -> float:
        """The amplitude of a regular incident wave, sqrt(2 E_I), when the band holds its fundamental."""
        return float(np.sqrt(2.0 * self.incident_energy))

    @property
    def reflected_amplitude(self) -> float:
        """The amplitude of a regular reflected wave, sqrt(2 E_R)."""
        return float(np.sqrt(2.0 * self.reflected_energy))

    @property
    def incident_hm0(self) -> float:
        """The spectral significant height of the incident waves over the band, 4 sqrt(E_I)."""
        return float(4.0 * np.sqrt(self.incident_energy))


def separate_incident_reflected(eta1: np.ndarray, eta2: np.ndarray, dt: float, spacing: float,
                                depth: float, g: float = STANDARD_GRAVITY,
                                band: tuple[float, float] | None = None, window: str | None = None,
                                limits: tuple[float, float] = (0.05, 0.45)) -> ReflectionAnalysis:
    """Incident and reflected waves from two gauges ``spacing`` apart along the flume, gauge 2
    the further from the paddle, sampled together every ``dt`` (Goda & Suzuki 1976,
    "Estimation of incident and reflected waves in random wave experiments", Proc. 15th ICCE,
    their two-gauge formulas in complex form). Each record's mean is removed; at each FFT bin
    the complex amplitudes (eta = Re[Z exp(i omega t)], numpy's transform sign) of an incident
    wave towards +x and a reflected one towards -x satisfy

        Z1 = A_I + A_R,   Z2 = A_I exp(-i k D) + A_R exp(+i k D),   D = spacing,

    so A_I = (Z1 exp(ikD) - Z2) / (2i sin kD) and A_R = (Z2 - Z1 exp(-ikD)) / (2i sin kD), with
    k of the bin's frequency. Bins where sin kD is near zero are skipped: only those with
    ``limits[0]`` < D/L < ``limits[1]`` count, Goda & Suzuki's recommended 0.05 to 0.45 by
    default, within ``band`` (f_lo, f_hi) in Hz if given. E_I and E_R are sums of |A|^2 / 2 over
    those bins and Kr = sqrt(E_R / E_I).

    A regular wave gives its amplitude as sqrt(2 E) over a band around 1/T. Energy that
    leaks into a bin from another frequency is separated with the bin's k, not its own: over a
    whole number of periods (or a synthetic random sea on the FFT's bins) the default
    rectangular window leaves every component in its own bin and the separation is exact;
    otherwise use ``window="hann"``, which keeps the leakage within a few bins. Over N periods
    of a regular wave that leaves amplitudes within about 0.1 % but a progressive wave a
    spurious Kr of about 0.6 / N (0.015 over 40 periods, 0.003 over 200)."""
    z1, z2, f = _spectra(np.asarray(eta1, dtype=float), np.asarray(eta2, dtype=float), dt, window)
    k = np.asarray(wavenumber(2.0 * np.pi * f, depth, g))
    ratio = spacing * k / (2.0 * np.pi)
    keep = (ratio > limits[0]) & (ratio < limits[1])
    if band is not None:
        keep &= (f >= band[0]) & (f <= band[1])
    if not keep.any():
        raise ValueError(f"no frequency has {limits[0]} < spacing/L < {limits[1]} in the band: "
                         f"spacing {spacing} m against wavelengths {2 * np.pi / k.max():.3g} to "
                         f"{2 * np.pi / k.min():.3g} m")
    shift = np.exp(1j * k[keep] * spacing)
    sine = 2j * np.sin(k[keep] * spacing)
    a_i = (z1[keep] * shift - z2[keep]) / sine
    a_r = (z2[keep] - z1[keep] / shift) / sine
    e_i, e_r = 0.5 * float(np.sum(np.abs(a_i) ** 2)), 0.5 * float(np.sum(np.abs(a_r) ** 2))
    return ReflectionAnalysis(f[keep], np.abs(a_i), np.abs(a_r), e_i, e_r, float(np.sqrt(e_r / e_i)))


def _spectra(eta1: np.ndarray, eta2: np.ndarray, dt: float, window: str | None
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    if eta1.shape != eta2.shape or eta1.ndim != 1:
        raise ValueError(f"the gauge records must be 1-D and of one length, not {eta1.shape} and {eta2.shape}")
    n = eta1.size
    if window is None:
        w = np.ones(n)
    elif window == "hann":
        w = np.hanning(n)
    else:
        raise ValueError(f"window must be None or 'hann', not {window!r}")
    # Scaled by the window's rms so that sum |Z|^2 / 2 is the record's variance (Parseval).
    scale = 2.0 / (n * np.sqrt(np.mean(w * w)))
    z1 = np.fft.rfft(w * (eta1 - eta1.mean())) * scale
    z2 = np.fft.rfft(w * (eta2 - eta2.mean())) * scale
    f = np.fft.rfftfreq(n, dt)
    return z1[1:], z2[1:], f[1:]


# -- zero crossings -----------------------------------------------------------------------

def zero_crossing_waves(eta: np.ndarray, dt: float = 1.0, down_crossing: bool = True
                        ) -> tuple[np.ndarray, np.ndarray]:
    """(heights, periods) of the complete waves of a gauge record by zero down-crossing (or
    up-crossing) analysis about the record's mean (e.g. Goda 2010, Random Seas and Design of
    Maritime Structures, chapter 2): a wave runs from one crossing to the next, its height is
    its highest crest minus its lowest trough, its period the time between the crossings
    (located by linear interpolation). Each extreme is
    refined by a parabola through the three samples around it, since the highest sample of a
    crest misses the top by about (pi dt / T)^2 / 2 of the amplitude. Parts before the first
    and after the last crossing are not complete waves and are left out."""
    e, i = _crossings(eta, down_crossing)
    s = e if down_crossing else -e
    times = (i + s[i] / (s[i] - s[i + 1])) * dt
    heights = [_extreme(e, a + 1, b + 1, 1.0) + _extreme(e, a + 1, b + 1, -1.0) for a, b in pairwise(i)]
    return np.asarray(heights, dtype=float), np.diff(times)


def crest_elevations(eta: np.ndarray, down_crossing: bool = True) -> np.ndarray:
    """The crest of each complete wave of a gauge record above the record's mean, the waves of
    :func:`zero_crossing_waves` (parabola-refined the same way). For a second-order Stokes wave
    it is H/2 plus the second harmonic's amplitude (:func:`stokes_second_order_elevation`)."""
    e, i = _crossings(eta, down_crossing)
    return np.asarray([_extreme(e, a + 1, b + 1, 1.0) for a, b in pairwise(i)], dtype=float)


def _crossings(eta: np.ndarray, down_crossing: bool) -> tuple[np.ndarray, np.ndarray]:
    # (the record about its mean, the sample index before each zero down- or up-crossing)
    e = np.asarray(eta, dtype=float)
    e = e - e.mean()
    s = e if down_crossing else -e
    return e, np.flatnonzero((s[:-1] > 0.0) & (s[1:] <= 0.0))


def _extreme(e: np.ndarray, start: int, stop: int, sign: float) -> float:
    # sign * (the crest, sign = +1, or the trough, sign = -1) of e[start:stop], parabola-refined.
    j = start + int(np.argmax(sign * e[start:stop]))
    top = sign * e[j]
    if 0 < j < e.size - 1:
        before, after = sign * e[j - 1], sign * e[j + 1]
        curvature = before - 2.0 * top + after
        if curvature < 0.0:
            top -= (before - after) ** 2 / (8.0 * curvature)
    return float(top)


def wave_height(eta: np.ndarray, down_crossing: bool = True) -> float:
    """The mean height of the complete waves of a regular-wave gauge record, by zero
    down-crossing (or up-crossing) analysis (:func:`zero_crossing_waves`); NaN if the record
    holds no complete wave."""
    heights, _ = zero_crossing_waves(eta, 1.0, down_crossing)
    return float(heights.mean()) if heights.size else float("nan")


def mean_period(eta: np.ndarray, dt: float, down_crossing: bool = True) -> float:
    """The mean zero-crossing period of a gauge record sampled every ``dt``
    (:func:`zero_crossing_waves`); NaN if it holds no complete wave."""
    _, periods = zero_crossing_waves(eta, dt, down_crossing)
    return float(periods.mean()) if periods.size else float("nan")


# -- EurOtop overtopping ------------------------------------------------------------------

def eurotop_discharge_slope(hm0: Real, tm_10: Real, slope: float, freeboard: Real,
                            gamma_f: float = 1.0, gamma_beta: float = 1.0, gamma_b: float = 1.0,
                            gamma_v: float = 1.0, gamma_star: float = 1.0,
                            g: float = STANDARD_GRAVITY, design: bool = False) -> Real:
    """The mean overtopping discharge q (m^3/s per m of crest) of a smooth sloping dike or
    embankment seawall (EurOtop 2018, Manual on wave overtopping of sea defences and related
    structures, 2nd ed., van der Meer et al., eqs 5.10 and 5.11, the mean-value approach):

        q / sqrt(g Hm0^3) = 0.023 / sqrt(tan a) gamma_b xi exp(-(2.7 Rc / (xi Hm0 gamma_b gamma_f gamma_beta gamma_v))^1.3)
        with at most       0.09 exp(-(1.5 Rc / (Hm0 gamma_f gamma_beta gamma_star))^1.3),

    xi = xi_m-1,0 = tan a / sqrt(2 pi Hm0 / (g Tm-1,0^2)), ``slope`` = tan a, ``freeboard`` Rc
    >= 0 (m), ``hm0`` and ``tm_10`` at the toe. ``design=True`` takes the manual's more
    conservative design-or-assessment set of eqs 5.12-5.13 instead (0.026 and 2.5; 0.1035 and
    1.35). The fits are to irregular waves on slopes of roughly 1:2 to 1:10 with xi below
    about 5 (steeper slopes have their own eq 5.18, not given here). A regular wave of height
    H and period T is commonly compared with Hm0 = H and Tm-1,0 = T, but regular waves of one
    height either all overtop or none do, so near the threshold a regular wave's q can differ
    from these by orders of magnitude."""
    c1, c2, c3, c4 = (0.026, 2.5, 0.1035, 1.35) if design else (0.023, 2.7, 0.09, 1.5)
    h = np.asarray(hm0, dtype=float)
    xi = slope / np.sqrt(2.0 * np.pi * h / (g * np.square(tm_10)))
    relative = np.asarray(freeboard, dtype=float) / h
    breaking = c1 / np.sqrt(slope) * gamma_b * xi * np.exp(
        -(c2 * relative / (xi * gamma_b * gamma_f * gamma_beta * gamma_v)) ** 1.3)
    cap = c3 * np.exp(-(c4 * relative / (gamma_f * gamma_beta * gamma_star)) ** 1.3)
    return _like(np.minimum(breaking, cap) * np.sqrt(g * h ** 3), hm0, tm_10, freeboard)


def eurotop_discharge_vertical(hm0: Real, freeboard: Real, g: float = STANDARD_GRAVITY) -> Real:
    """The mean overtopping discharge q (m^3/s per m) of a plain vertical wall whose foreshore
    does not influence the waves (deep water at the toe), EurOtop 2018 (2nd ed.), eq 7.1, mean
    value: q / sqrt(g Hm0^3) = 0.047 exp(-(2.35 Rc / Hm0)^1.3) (the design set is not given
    here). Fitted to irregular waves; for a regular wave see :func:`eurotop_discharge_slope`.
    Where the foreshore does shape the waves use :func:`eurotop_discharge_vertical_foreshore`."""
    h = np.asarray(hm0, dtype=float)
    q = 0.047 * np.exp(-(2.35 * np.asarray(freeboard, dtype=float) / h) ** 1.3)
    return _like(q * np.sqrt(g * h ** 3), hm0, freeboard)


def eurotop_impulsiveness(hm0: Real, tm_10: Real, toe_depth: Real, g: float = STANDARD_GRAVITY) -> Real:
    """The wave-impulsiveness parameter h^2 / (Hm0 L_m-1,0) of a vertical wall on an
    influencing foreshore, L_m-1,0 = g Tm-1,0^2 / (2 pi) and h the depth at the toe (EurOtop
    2018, section 7.3): above 0.23 the waves reach the wall non-impulsively, at or below it
    they break onto it."""
    length = g * np.square(np.asarray(tm_10, dtype=float)) / (2.0 * np.pi)
    return _like(np.square(toe_depth) / (np.asarray(hm0, dtype=float) * length), hm0, tm_10, toe_depth)


def eurotop_discharge_vertical_foreshore(hm0: Real, tm_10: Real, freeboard: Real, toe_depth: Real,
                                         g: float = STANDARD_GRAVITY) -> Real:
    """The mean overtopping discharge q (m^3/s per m) of a plain vertical wall on a foreshore
    that influences the waves (EurOtop 2018, 2nd ed., section 7.3, mean values), by the regime
    of :func:`eurotop_impulsiveness`:

        non-impulsive, h^2 / (Hm0 L) > 0.23 (eq 7.5):  q / sqrt(g Hm0^3) = 0.05 exp(-2.78 Rc / Hm0)
        impulsive, Rc/Hm0 < 1.35 (eq 7.7):  q / sqrt(g Hm0^3) = 0.011 (Hm0 / (h s))^0.5 exp(-2.2 Rc / Hm0)
        impulsive, Rc/Hm0 >= 1.35 (eq 7.8): q / sqrt(g Hm0^3) = 0.0014 (Hm0 / (h s))^0.5 (Rc / Hm0)^-3

    with s = s_m-1,0 = Hm0 / L_m-1,0, so that Hm0 / (h s) = L_m-1,0 / h. The two impulsive
    branches meet at Rc/Hm0 = 1.35 to within 1 %. The manual's other limits of these fits
    (ranges of h/Hm0 and of the steepness) are not checked here."""
    h, rc = np.asarray(hm0, dtype=float), np.asarray(freeboard, dtype=float)
    relative = rc / h
    length = g * np.square(np.asarray(tm_10, dtype=float)) / (2.0 * np.pi)
    breaking = np.sqrt(length / np.asarray(toe_depth, dtype=float))
    with np.errstate(divide="ignore"):
        impulsive = np.where(relative < 1.35, 0.011 * breaking * np.exp(-2.2 * relative),
                             0.0014 * breaking * relative ** -3.0)
    regime = np.asarray(eurotop_impulsiveness(hm0, tm_10, toe_depth, g)) > 0.23
    q = np.where(regime, 0.05 * np.exp(-2.78 * relative), impulsive)
    return _like(q * np.sqrt(g * h ** 3), hm0, tm_10, freeboard, toe_depth)


# -- gauge records ------------------------------------------------------------------------

def whole_periods(times: np.ndarray, values: np.ndarray, period: float, start: float, end: float,
                  per_period: int = 64) -> np.ndarray:
    """A gauge record resampled (linearly) on ``per_period`` equal steps per period over the
    largest whole number of periods from ``start`` that ends by ``end``: the record the
    zero-crossing and the two-gauge analyses of a regular wave take, whose fundamental then
    falls on an FFT bin (no leakage, :func:`separate_incident_reflected`)."""
    count = int(np.floor((min(end, float(times[-1])) - start) / period + 1e-9))
    if count < 1:
        raise ValueError(f"the record from {start} s to {end} s holds no whole period of {period} s")
    grid = start + np.arange(count * per_period) * (period / per_period)
    return np.interp(grid, times, values)
