"""sphfw_std.theory.waves: the dispersion relation, the wave-makers' transfer functions and Madsen's
second-order piston term, the Stokes second-order surface, the JONSWAP sea, the two-gauge
reflection analysis, zero-crossing heights and EurOtop's overtopping discharges."""
from __future__ import annotations

import warnings

import numpy as np
import pytest
from scipy.integrate import quad
from sphfw_std.theory import waves
from sphfw_std.theory.measures import STANDARD_GRAVITY as G

DEPTH, PERIOD = 0.5, 1.5
"""A laboratory flume: kh = 1.11, L = 2.83 m."""


# -- dispersion ---------------------------------------------------------------------------

def test_wavenumber_solves_the_dispersion_relation_from_shallow_to_deep_water() -> None:
    k0h = np.logspace(-8, 2.5, 200)  # kh from 1e-4 to 316
    omega = np.sqrt(k0h * G / DEPTH)
    k = waves.wavenumber(omega, DEPTH)
    residual = G * k * np.tanh(k * DEPTH) / omega**2 - 1.0
    assert np.max(np.abs(residual)) < 1e-12
    # The limits: omega = k sqrt(g h) in shallow water, omega^2 = g k in deep water.
    assert k[0] * np.sqrt(G * DEPTH) / omega[0] == pytest.approx(1.0, rel=1e-7)
    assert k[-1] * G / omega[-1] ** 2 == pytest.approx(1.0, rel=1e-12)
    assert waves.wavenumber(0.0, DEPTH) == 0.0
    assert isinstance(waves.wavenumber(2.0, DEPTH), float)


def test_wavelength_is_consistent_with_the_linear_dispersion_relation() -> None:
    length = waves.wavelength(PERIOD, DEPTH)
    assert isinstance(length, float)
    # L = g T^2 / (2 pi) tanh(2 pi h / L), the dispersion relation written for L.
    assert length == pytest.approx(G * PERIOD**2 / (2 * np.pi) * np.tanh(2 * np.pi * DEPTH / length), rel=1e-12)
    assert length == pytest.approx(2.8265, abs=1e-4)


# -- wave-makers --------------------------------------------------------------------------

def test_transfer_functions_are_biesels_and_have_the_right_limits() -> None:
    kh = np.linspace(0.01, 20.0, 300)
    piston = 2 * np.sinh(kh) ** 2 / (np.sinh(kh) * np.cosh(kh) + kh)
    flap = 4 * np.sinh(kh) / kh * (kh * np.sinh(kh) - np.cosh(kh) + 1) / (np.sinh(2 * kh) + 2 * kh)
    np.testing.assert_allclose(waves.piston_transfer(kh), piston, rtol=1e-12)
    np.testing.assert_allclose(waves.flap_transfer(kh), flap, rtol=1e-10)
    # Shallow water: H/S -> kh (piston), kh/2 (flap); deep: both -> 2, the flap as 2 (1 - 1/kh).
    assert waves.piston_transfer(1e-5) == pytest.approx(1e-5, rel=1e-9)
    assert waves.flap_transfer(1e-5) == pytest.approx(0.5e-5, rel=1e-9)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no overflow in very deep water
        assert waves.piston_transfer(1000.0) == 2.0
        assert waves.flap_transfer(1000.0) == pytest.approx(2.0 * (1.0 - 1e-3), rel=1e-12)
        assert waves.piston_transfer(0.0) == 0.0 and waves.flap_transfer(0.0) == 0.0


def _madsen_from_fluxes(height: float, period: float, depth: float) -> float:
    """A2 rebuilt from the fluxes the paddle has to supply: the cos(2 omega t) part of
    h dX2/dt = int u2 dz + X1 dQ1/dx at x = 0, with u2 from the Stokes second-order potential
    (3/8) a^2 omega cosh 2k(z+h) / sinh^4 kh sin 2(kx - omega t), Q1 the depth integral of the
    linear u1, both integrated numerically, and X1 = (S/2) sin(omega t)."""
    omega = 2 * np.pi / period
    k = waves.wavenumber(omega, depth)
    a = height / 2
    stroke = height / waves.piston_transfer(k * depth)

    def u1(x: float, z: float, t: float) -> float:
        return a * omega * np.cosh(k * (z + depth)) / np.sinh(k * depth) * np.cos(k * x - omega * t)

    def u2(z: float, t: float) -> float:
        return 0.75 * a * a * omega * k * np.cosh(2 * k * (z + depth)) / np.sinh(k * depth) ** 4 * np.cos(-2 * omega * t)

    def flux1(x: float, t: float) -> float:
        return quad(lambda z: u1(x, z, t), -depth, 0.0)[0]

    def paddle_flux(t: float) -> float:
        dx = 1e-4 / k
        bound = quad(lambda z: u2(z, t), -depth, 0.0)[0]
        return bound + stroke / 2 * np.sin(omega * t) * (flux1(dx, t) - flux1(-dx, t)) / (2 * dx)

    times = np.arange(32) * period / 32
    cos2 = 2 * np.mean([paddle_flux(t) * np.cos(2 * omega * t) for t in times])
    return cos2 / (2 * omega * depth)


@pytest.mark.parametrize(("height", "period", "depth"), [(0.05, 1.5, 0.5), (0.02, 3.0, 0.2), (0.1, 1.0, 1.0)])
def test_madsen_second_order_stroke_supplies_the_bound_harmonics_flux(height: float, period: float, depth: float
                                                                      ) -> None:
    # The closed form against the flux balance it comes from, integrated numerically.
    assert waves.piston_second_order_amplitude(height, period, depth) == pytest.approx(
        _madsen_from_fluxes(height, period, depth), rel=1e-6)


def test_madsen_second_order_stroke_limits_and_sign() -> None:
    # Shallow water: the bound harmonic's term 3 H^2 / (32 h (kh)^3) dominates and pushes with
    # the crest (A2 > 0); deep water: only the displacement term -H^2 / (16 h m1) -> -H^2/(32 h).
    h, height = 0.2, 0.01
    kh = waves.wavenumber(2 * np.pi / 20.0, h) * h
    shallow = waves.piston_second_order_amplitude(height, 20.0, h)
    assert shallow > 0
    assert shallow == pytest.approx(3 * height**2 / (32 * h * kh**3), rel=0.01)
    deep = waves.piston_second_order_amplitude(height, 0.3, h)  # kh = 8.9
    assert deep == pytest.approx(-(height**2) / (32 * h), rel=1e-3)
    assert waves.piston_second_order_amplitude(np.array([0.05, 0.1]), PERIOD, DEPTH).shape == (2,)


# -- Stokes second order ------------------------------------------------------------------

def test_stokes_second_order_surface() -> None:
    height = 0.06
    k = waves.wavenumber(2 * np.pi / PERIOD, DEPTH)
    length = 2 * np.pi / k
    t = np.linspace(0.0, PERIOD, 2001)[:-1]
    eta = waves.stokes_second_order_elevation(0.0, t, height, PERIOD, DEPTH)
    spectrum = np.fft.rfft(eta) * 2 / t.size
    kh = k * DEPTH
    second = np.pi * height**2 / (8 * length) * np.cosh(kh) * (2 + np.cosh(2 * kh)) / np.sinh(kh) ** 3
    assert abs(spectrum[1]) == pytest.approx(height / 2, rel=1e-12)
    assert abs(spectrum[2]) == pytest.approx(second, rel=1e-12)
    assert eta.max() - eta.min() == pytest.approx(height, rel=1e-12)  # crest up, trough up: H kept
    assert eta.max() == pytest.approx(height / 2 + second, rel=1e-12)
    assert abs(eta.mean()) < 1e-15
    # Travels towards +x: the crest at x = 0, t = 0 is at x = c t later.
    c = length / PERIOD
    assert waves.stokes_second_order_elevation(c * 0.3, 0.3, height, PERIOD, DEPTH) == pytest.approx(eta.max())
    # Deep water: the classical second harmonic k a^2 / 2.
    deep = waves.stokes_second_order_elevation(0.0, 0.0, 0.02, 0.5, 10.0)
    k_deep = (2 * np.pi / 0.5) ** 2 / G
    assert deep == pytest.approx(0.01 + k_deep * 0.01**2 / 2, rel=1e-12)


# -- JONSWAP ------------------------------------------------------------------------------

@pytest.mark.parametrize("gamma", [1.0, 2.0, 3.3, 5.0, 7.0])
def test_jonswap_spectrum_energy_is_godas(gamma: float) -> None:
    # Goda's hs is H_1/3: beta_J's first factor alone gives m0 = hs^2 / 16 to 0.5 % (the fit;
    # at most 0.42 % for gamma = 2), and its second, 1.094 - 0.01915 ln gamma, raises m0 by that
    # factor so that the records' H_1/3 (about 3.8 sqrt(m0)) is hs.
    hs, tp = 0.1, 1.6
    m0 = quad(lambda f: waves.jonswap_spectrum(f, hs, tp, gamma), 0.01, 40.0, points=[1 / tp], limit=400)[0]
    assert m0 / (hs**2 / 16) == pytest.approx(1.094 - 0.01915 * np.log(gamma), rel=0.005)
    f = np.linspace(0.3, 3.0, 27001) / tp
    assert f[np.argmax(waves.jonswap_spectrum(f, hs, tp, gamma))] == pytest.approx(1 / tp, rel=1e-3)
    assert waves.jonswap_spectrum(0.0, hs, tp, gamma) == 0.0


def test_jonswap_components() -> None:
    hs, tp = 0.1, 1.6
    c = waves.jonswap_components(hs, tp)
    assert c.frequencies.size == c.amplitudes.size == c.phases.size == 200
    df = np.diff(c.frequencies)
    np.testing.assert_allclose(df, 2.5 / tp / 200, rtol=1e-9)
    assert c.frequencies[0] - df[0] / 2 == pytest.approx(0.5 / tp) and c.frequencies[-1] + df[0] / 2 == pytest.approx(3 / tp)
    # sum a_i^2 / 2 is the midpoint rule for m0 over 0.5-3 fp, which holds 99.0 % of the
    # spectrum for gamma = 3.3; with Goda's 1.0711 hs^2 / 16 over all f (0.997 of it from the
    # fit) the discrete m0 is 0.987 of (1.094 - 0.01915 ln 3.3) hs^2 / 16.
    band = quad(lambda f: waves.jonswap_spectrum(f, hs, tp), 0.5 / tp, 3 / tp, points=[1 / tp])[0]
    m0 = np.sum(c.amplitudes**2) / 2
    assert m0 == pytest.approx(band, rel=2e-3)
    assert m0 / ((1.094 - 0.01915 * np.log(3.3)) * hs**2 / 16) == pytest.approx(0.987, abs=0.002)
    assert np.all((c.phases >= 0) & (c.phases < 2 * np.pi))
    np.testing.assert_array_equal(waves.jonswap_components(hs, tp).phases, c.phases)
    assert not np.allclose(waves.jonswap_components(hs, tp, seed=1).phases, c.phases)


# -- incident and reflected waves ---------------------------------------------------------

K = waves.wavenumber(2 * np.pi / PERIOD, DEPTH)
SPACING = 0.25 * 2 * np.pi / K  # a quarter wavelength, the middle of Goda & Suzuki's range
X1 = 2.3  # gauge 1's distance from the paddle; the analysis needs only the spacing


def _regular(t: np.ndarray, x: float, incident: float, reflected: float) -> np.ndarray:
    omega = 2 * np.pi / PERIOD
    return incident * np.cos(K * x - omega * t + 0.7) + reflected * np.cos(-K * x - omega * t + 2.1)


def _regular_pair(periods: float, incident: float, reflected: float) -> tuple[np.ndarray, np.ndarray, float]:
    dt = PERIOD / 40
    t = np.arange(round(periods * PERIOD / dt)) * dt
    return _regular(t, X1, incident, reflected), _regular(t, X1 + SPACING, incident, reflected), dt


BAND = (0.5 / PERIOD, 1.5 / PERIOD)


def test_regular_incident_and_reflected_waves_over_whole_periods_are_exact() -> None:
    eta1, eta2, dt = _regular_pair(40, 0.02, 0.006)
    result = waves.separate_incident_reflected(eta1, eta2, dt, SPACING, DEPTH, band=BAND)
    assert result.incident_amplitude == pytest.approx(0.02, rel=1e-9)
    assert result.reflected_amplitude == pytest.approx(0.006, rel=1e-9)
    assert result.reflection_coefficient == pytest.approx(0.3, rel=1e-9)
    assert result.incident_hm0 == pytest.approx(4 * 0.02 / np.sqrt(2), rel=1e-9)
    # Swapping the gauges turns the flume round: the reflected wave becomes the incident one.
    swapped = waves.separate_incident_reflected(eta2, eta1, dt, SPACING, DEPTH, band=BAND)
    assert swapped.incident_amplitude == pytest.approx(0.006, rel=1e-9)
    progressive = waves.separate_incident_reflected(*_regular_pair(40, 0.02, 0.0)[:2], dt, SPACING, DEPTH, band=BAND)
    assert progressive.reflection_coefficient < 1e-10
    assert progressive.incident_amplitude == pytest.approx(0.02, rel=1e-9)


def test_regular_waves_over_a_fraction_of_a_period_with_a_hann_window() -> None:
    eta1, eta2, dt = _regular_pair(40.37, 0.02, 0.006)
    result = waves.separate_incident_reflected(eta1, eta2, dt, SPACING, DEPTH, band=BAND, window="hann")
    assert result.incident_amplitude == pytest.approx(0.02, rel=0.01)  # measured: +0.03 %
    assert result.reflection_coefficient == pytest.approx(0.3, rel=0.01)  # measured: +0.1 %
    # Leakage separated with the bins' own k: a spurious Kr of about 0.6 / periods.
    eta1, eta2, dt = _regular_pair(200.37, 0.02, 0.0)
    progressive = waves.separate_incident_reflected(eta1, eta2, dt, SPACING, DEPTH, band=BAND, window="hann")
    assert progressive.reflection_coefficient < 0.005  # measured: 0.0030
    assert progressive.incident_amplitude == pytest.approx(0.02, rel=1e-3)


def _random_pair(duration: float, kr: float) -> tuple[np.ndarray, np.ndarray, float]:
    c = waves.jonswap_components(0.05, PERIOD)
    dt = 0.05
    t = np.arange(round(duration / dt)) * dt
    k = np.asarray(waves.wavenumber(2 * np.pi * c.frequencies, DEPTH))[:, None]
    reflected_phase = np.random.default_rng(5).uniform(0.0, 2 * np.pi, c.phases.size)[:, None]
    phase = 2 * np.pi * c.frequencies[:, None] * t

    def eta(x: float) -> np.ndarray:
        return (c.amplitudes[:, None] * (np.cos(phase - k * x + c.phases[:, None])
                                         + kr * np.cos(phase + k * x + reflected_phase))).sum(axis=0)

    return eta(X1), eta(X1 + 0.3), dt


def test_random_incident_and_reflected_waves() -> None:
    # The components are odd multiples of df/2 (df = 2.5 fp / 200): over 2/df = 240 s every one
    # sits on an FFT bin and the separation is exact; over 600 s the Hann window leaves 0.01 %.
    eta1, eta2, dt = _random_pair(2 / (2.5 / PERIOD / 200), 0.3)
    exact = waves.separate_incident_reflected(eta1, eta2, dt, 0.3, DEPTH)
    assert exact.reflection_coefficient == pytest.approx(0.3, rel=1e-9)
    # The gauges 0.3 m apart resolve 0.35-1.53 Hz (0.05 < D/L < 0.45), 0.53-2.3 fp.
    assert exact.frequencies.min() == pytest.approx(0.354, abs=0.005) and exact.frequencies.max() == pytest.approx(1.53, abs=0.01)
    eta1, eta2, dt = _random_pair(600.0, 0.3)
    windowed = waves.separate_incident_reflected(eta1, eta2, dt, 0.3, DEPTH, window="hann")
    assert windowed.reflection_coefficient == pytest.approx(0.3, rel=0.01)
    eta1, eta2, dt = _random_pair(2 / (2.5 / PERIOD / 200), 0.0)
    assert waves.separate_incident_reflected(eta1, eta2, dt, 0.3, DEPTH).reflection_coefficient < 1e-10


def test_separation_rejects_a_spacing_that_resolves_nothing() -> None:
    eta1, eta2, dt = _regular_pair(40, 0.02, 0.0)
    with pytest.raises(ValueError, match="spacing/L"):
        waves.separate_incident_reflected(eta1, eta2, dt, 0.01 * SPACING, DEPTH, band=BAND)
    with pytest.raises(ValueError, match="one length"):
        waves.separate_incident_reflected(eta1, eta2[:-1], dt, SPACING, DEPTH)


# -- zero crossings -----------------------------------------------------------------------

def test_zero_crossing_height_and_period_of_a_sinusoid() -> None:
    dt = PERIOD / 37.3  # not a whole number of samples a period
    t = np.arange(round(20.6 * PERIOD / dt)) * dt
    eta = 0.03 * np.sin(2 * np.pi * t / PERIOD + 0.4) + 0.01  # about a non-zero level
    for down in (True, False):
        heights, periods = waves.zero_crossing_waves(eta, dt, down)
        assert heights.size == (20 if down else 19)  # whole waves in 20.6 periods, by this phase
        np.testing.assert_allclose(heights, 0.06, rtol=1e-4)  # parabola-refined extremes
        assert waves.wave_height(eta, down) == pytest.approx(0.06, rel=1e-4)
        assert waves.mean_period(eta, dt, down) == pytest.approx(PERIOD, rel=1e-4)
        np.testing.assert_allclose(periods, PERIOD, rtol=2e-3)
    assert np.isnan(waves.wave_height(eta[:30]))


def test_zero_crossing_height_of_a_stokes_second_order_record() -> None:
    # Crest and trough both rise by the second harmonic's amplitude: the height is H.
    dt = PERIOD / 50.0
    t = np.arange(round(15.4 * PERIOD / dt)) * dt
    eta = waves.stokes_second_order_elevation(1.0, t, 0.06, PERIOD, DEPTH)
    assert waves.wave_height(eta) == pytest.approx(0.06, rel=1e-4)
    assert waves.mean_period(eta, dt) == pytest.approx(PERIOD, rel=1e-4)



def test_crests_of_a_stokes_second_order_record_stand_above_half_the_height() -> None:
    # The crest is H/2 plus the second harmonic's amplitude, pi H^2 / (8 L) cosh kh (2 + cosh 2kh)
    # / sinh^3 kh in Dean & Dalrymple's form (the code evaluates it through tanh kh); the record
    # holds whole periods, so its mean is the still-water level.
    dt = PERIOD / 50.0
    t = np.arange(15 * 50) * dt
    height = 0.06
    eta = waves.stokes_second_order_elevation(1.0, t, height, PERIOD, DEPTH)
    k = waves.wavenumber(2 * np.pi / PERIOD, DEPTH)
    kh = k * DEPTH
    second = np.pi * height**2 / (8 * (2 * np.pi / k)) * np.cosh(kh) * (2 + np.cosh(2 * kh)) / np.sinh(kh) ** 3
    crests = waves.crest_elevations(eta)
    assert crests.size == 14
    np.testing.assert_allclose(crests, height / 2 + second, rtol=1e-4)
    assert second > 0.03 * height  # 380 times the tolerance: the test tells the second harmonic from none

# -- EurOtop ------------------------------------------------------------------------------

def test_eurotop_slope_against_hand_values() -> None:
    # Hm0 = 1 m, Tm-1,0 = 5 s: L = 9.81 * 25 / (2 pi) = 39.03 m, s = 0.025620, sqrt(s) = 0.16006.
    # 1:6: xi = 0.16667 / 0.16006 = 1.04128. Breaking, eq 5.10 with Rc = 2 m:
    #   0.023 / sqrt(0.16667) * 1.04128 = 0.058664; (2.7 * 2 / 1.04128)^1.3 = 5.18592^1.3 = 8.4966;
    #   q* = 0.058664 * exp(-8.4966) = 0.058664 * 2.0420e-4 = 1.1979e-5,
    # under eq 5.11's 0.09 exp(-(1.5 * 2)^1.3) = 0.09 exp(-4.17124) = 1.3893e-3, so
    #   q = 1.1979e-5 * sqrt(9.81 * 1^3) = 1.1979e-5 * 3.13209 = 3.7520e-5 m^3/s/m.
    assert waves.eurotop_discharge_slope(1.0, 5.0, 1 / 6, 2.0) == pytest.approx(3.7520e-5, rel=1e-3)
    # 1:3: xi = 2.0825, eq 5.10 gives 0.082961 * exp(-(5.4 / 2.0825)^1.3) = 0.082961 * 0.031707
    # = 2.6305e-3 > 1.3893e-3: eq 5.11 caps it, q = 1.3893e-3 * 3.13209 = 4.3514e-3 m^3/s/m.
    assert waves.eurotop_discharge_slope(1.0, 5.0, 1 / 3, 2.0) == pytest.approx(4.3514e-3, rel=1e-3)


def test_eurotop_slope_cap_monotonicity_and_factors() -> None:
    rc = np.linspace(0.0, 4.0, 81)
    for slope in (1 / 2, 1 / 3, 1 / 6):
        q = waves.eurotop_discharge_slope(1.5, 6.0, slope, rc)
        cap = 0.09 * np.exp(-((1.5 * rc / 1.5) ** 1.3)) * np.sqrt(G * 1.5**3)
        assert np.all(q <= cap * (1 + 1e-12))
        assert np.all(np.diff(q) < 0)
    # Steep slope, no freeboard: the cap 0.09 sqrt(g Hm0^3).
    assert waves.eurotop_discharge_slope(1.0, 5.0, 1 / 2, 0.0) == pytest.approx(0.09 * np.sqrt(G), rel=1e-12)
    mean = waves.eurotop_discharge_slope(1.0, 5.0, 1 / 4, 1.5)
    assert waves.eurotop_discharge_slope(1.0, 5.0, 1 / 4, 1.5, design=True) > mean
    assert waves.eurotop_discharge_slope(1.0, 5.0, 1 / 4, 1.5, gamma_f=0.7) < mean
    assert waves.eurotop_discharge_slope(1.0, 5.0, 1 / 4, 1.5, gamma_beta=0.9) < mean


def test_eurotop_vertical_walls() -> None:
    # Eq 7.1, Hm0 = 1 m, Rc = 1.5 m: (2.35 * 1.5)^1.3 = 3.525^1.3 = 5.14421,
    # q = 0.047 exp(-5.14421) sqrt(9.81) = 0.047 * 5.8355e-3 * 3.13209 = 8.5904e-4 m^3/s/m.
    assert waves.eurotop_discharge_vertical(1.0, 1.5) == pytest.approx(8.5904e-4, rel=1e-3)
    rc = np.linspace(0.1, 3.0, 30)
    assert np.all(np.diff(waves.eurotop_discharge_vertical(1.0, rc)) < 0)
    # Impulsiveness h^2 / (Hm0 L): Hm0 = 1 m, T = 6 s (L = 56.21 m), h = 4 m: 16 / 56.21 = 0.2847.
    assert waves.eurotop_impulsiveness(1.0, 6.0, 4.0) == pytest.approx(0.2847, rel=1e-3)
    # Non-impulsive (eq 7.5): 0.05 exp(-2.78 * 1.5) sqrt(9.81) = 0.05 * 0.015462 * 3.13209 = 2.4214e-3.
    assert waves.eurotop_discharge_vertical_foreshore(1.0, 6.0, 1.5, 4.0) == pytest.approx(2.4214e-3, rel=1e-3)
    # Impulsive at h = 2 m (0.0712 <= 0.23): the two branches of eqs 7.7 and 7.8 meet at
    # Rc/Hm0 = 1.35 to 1 %, and the discharge falls with the freeboard.
    assert waves.eurotop_impulsiveness(1.0, 6.0, 2.0) < 0.23
    below, above = waves.eurotop_discharge_vertical_foreshore(1.0, 6.0, np.array([1.35 - 1e-9, 1.35]), 2.0)
    assert below == pytest.approx(above, rel=0.01)
    q = waves.eurotop_discharge_vertical_foreshore(1.0, 6.0, np.linspace(0.2, 3.0, 57), 2.0)
    assert np.all(np.diff(q) < 0)
    # Eq 7.7 at Rc/Hm0 = 1: 0.011 sqrt(56.21 / 2) exp(-2.2) sqrt(9.81) = 0.011 * 5.3013 * 0.11080
    # * 3.13209 = 2.0238e-2 m^3/s/m.
    assert waves.eurotop_discharge_vertical_foreshore(1.0, 6.0, 1.0, 2.0) == pytest.approx(2.0238e-2, rel=1e-3)
