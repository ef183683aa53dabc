"""Exact solution of the Riemann problem of the 1D Euler equations for an ideal gas
(Toro 1999, Riemann Solvers and Numerical Methods for Fluid Dynamics, chapter 4): the star
pressure from Newton iteration on the pressure function (eqs 4.5-4.9, start 4.47 two-rarefaction
guess), then sampling of the wave pattern (section 4.5, figs 4.14-4.15)."""
from __future__ import annotations

import math

import numpy as np


def _pressure_function(p: float, rho: float, pk: float, c: float, gamma: float) -> tuple[float, float]:
    """f_K(p) and its derivative (Toro eqs 4.6, 4.7 and 4.37)."""
    if p > pk:  # shock
        a = 2.0 / ((gamma + 1.0) * rho)
        b = (gamma - 1.0) / (gamma + 1.0) * pk
        root = math.sqrt(a / (p + b))
        return (p - pk) * root, root * (1.0 - 0.5 * (p - pk) / (p + b))
    ratio = p / pk  # rarefaction
    f = 2.0 * c / (gamma - 1.0) * (ratio ** ((gamma - 1.0) / (2.0 * gamma)) - 1.0)
    return f, ratio ** (-(gamma + 1.0) / (2.0 * gamma)) / (rho * c)


def star_state(left: tuple[float, float, float], right: tuple[float, float, float], gamma: float) -> tuple[float, float]:
    """(p*, u*) for states (rho, u, p)."""
    rl, ul, pl = left
    rr, ur, pr = right
    cl, cr = math.sqrt(gamma * pl / rl), math.sqrt(gamma * pr / rr)
    z = (gamma - 1.0) / (2.0 * gamma)
    p = ((cl + cr - 0.5 * (gamma - 1.0) * (ur - ul)) / (cl / pl**z + cr / pr**z)) ** (1.0 / z)
    for _ in range(100):
        fl, dl = _pressure_function(p, rl, pl, cl, gamma)
        fr, dr = _pressure_function(p, rr, pr, cr, gamma)
        new = max(p - (fl + fr + ur - ul) / (dl + dr), 1e-12)
        if abs(new - p) < 1e-14 * (new + p):
            p = new
            break
        p = new
    fl, _ = _pressure_function(p, rl, pl, cl, gamma)
    fr, _ = _pressure_function(p, rr, pr, cr, gamma)
    return p, 0.5 * (ul + ur) + 0.5 * (fr - fl)


def _side(s: float, state: tuple[float, float, float], p_star: float, u_star: float, gamma: float,
          sign: float) -> tuple[float, float, float]:
    """Solution at x/t = s on one side of the contact; sign -1 for the left wave, +1 for the right."""
    rho, u, p = state
    c = math.sqrt(gamma * p / rho)
    g1, g2 = (gamma - 1.0) / (gamma + 1.0), (gamma - 1.0) / (2.0 * gamma)
    if p_star > p:  # shock (Toro 4.50-4.59)
        speed = u + sign * c * math.sqrt((gamma + 1.0) / (2.0 * gamma) * p_star / p + g2)
        if sign * (s - speed) > 0.0:
            return rho, u, p
        return rho * (p_star / p + g1) / (g1 * p_star / p + 1.0), u_star, p_star
    head = u + sign * c  # rarefaction (Toro 4.60-4.64)
    c_star = c * (p_star / p) ** g2
    tail = u_star + sign * c_star
    if sign * (s - head) > 0.0:
        return rho, u, p
    if sign * (s - tail) < 0.0:
        return rho * (p_star / p) ** (1.0 / gamma), u_star, p_star
    fan_u = 2.0 / (gamma + 1.0) * (-sign * c + 0.5 * (gamma - 1.0) * u + s)
    fan_c = 2.0 / (gamma + 1.0) * (c - sign * 0.5 * (gamma - 1.0) * (u - s))
    return rho * (fan_c / c) ** (2.0 / (gamma - 1.0)), fan_u, p * (fan_c / c) ** (2.0 * gamma / (gamma - 1.0))


def solution(x: np.ndarray, t: float, x0: float, left: tuple[float, float, float], right: tuple[float, float, float],
             gamma: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(rho, u, p) at positions x and time t > 0 for a diaphragm at x0."""
    p_star, u_star = star_state(left, right, gamma)
    out = np.empty((3, len(x)))
    for k, xk in enumerate(np.asarray(x, dtype=float)):
        s = (xk - x0) / t
        out[:, k] = _side(s, left, p_star, u_star, gamma, -1.0) if s < u_star else _side(s, right, p_star, u_star, gamma, 1.0)
    return out[0], out[1], out[2]
