"""The error of an eye tracker on a plane of gaze: calibration bias, tracker noise, fixational movements.

Gaze here lives on a 2D plane (the image of a camera, or the table top) measured
in *plane units*; :class:`PlaneScale` says how many units make a centimetre on the
table (``per_cm``) and a radian of eye rotation (``per_rad``) near the point looked
at. The benchmark's plane is the fisheye image (px; ``per_cm = f / d``,
``per_rad = f``); the synthetic user's is the table (cm; ``per_cm = 1``,
``per_rad = d`` in cm, d the eye's distance to the target).

Error model (``NOISE_MODELS["paper"]``, the default), added to the noise-free eye
position ``e(t)`` of one window:

    g(t) = e(t) + b + w(t),    b = |N(1.45, 0.40)| cm in a random direction (drawn once),
                               w(t) ~ N(0, 0.35 cm) per axis and sample,

and, inside each fixation, the fixational movements of :func:`fixational_noise`:
drift (a random walk, diffusion D = 0.01 cm^2/s: per step ``N(0, sqrt(2 D dt))`` per
axis) and microsaccades (Poisson, 1.5 per s; amplitude lognormal, median 0.3 deg,
sigma_log 0.5; random direction). The bias distribution was solved so that the
distance of fixation samples from the point looked at has the paper's mean 1.58 cm
and sd 0.62 cm ("glasses worn correctly"). Two harsher models for robustness:
``jitter`` (all white, sigma 1.26 cm per axis: Rayleigh mean 1.58, sd 0.83 cm) and
``ring`` (per-sample error of magnitude N(1.58, 0.62) cm in a random direction).

Every function draws from the caller's generator in a fixed order, so a seed gives
the same numbers on every machine; none raises on valid arrays.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PlaneScale:
    """Plane units per centimetre on the table (``per_cm``) and per radian of gaze angle (``per_rad``)."""

    per_cm: float
    per_rad: float


@dataclass(frozen=True)
class NoiseModel:
    """Tracker error (cm): bias magnitude ~ |N(bias_mean, bias_sd)| (none when bias_mean is 0), white
    noise sd per axis, and optionally a per-sample error of magnitude N(ring[0], ring[1])."""

    bias_mean: float
    bias_sd: float
    white: float
    ring: tuple[float, float] | None = None


#: The three error models (see the module docstring).
NOISE_MODELS: dict[str, NoiseModel] = {
    "paper": NoiseModel(bias_mean=1.45, bias_sd=0.40, white=0.35),
    "jitter": NoiseModel(bias_mean=0.0, bias_sd=0.0, white=1.26),
    "ring": NoiseModel(bias_mean=0.0, bias_sd=0.0, white=0.0, ring=(1.58, 0.62)),
}
#: Fixational movements: drift diffusion (cm^2/s), microsaccade rate (1/s), median amplitude (deg),
#: lognormal sigma, and how long before the first sample the movements start (s).
DRIFT_CM2_S = 0.01
MICROSACCADE_RATE_HZ = 1.5
MICROSACCADE_MEDIAN_DEG = 0.3
MICROSACCADE_SIGMA_LOG = 0.5
FIXATION_LEAD_S = 0.3


def fixational_noise(rng: np.random.Generator, times: np.ndarray, sc: PlaneScale) -> np.ndarray:
    """Drift + microsaccades (plane units, (N, 2)) at the sample ``times`` (s, increasing) of one fixation.

    Both start at ``times[0] - 0.3`` s from zero: drift is the cumulative sum of
    ``N(0, sqrt(2 D dt))`` cm steps, microsaccades the sum of the jumps made up to each time.
    """
    if times.size == 0:
        return np.zeros((0, 2))
    t0 = times[0] - FIXATION_LEAD_S
    dt = np.diff(np.concatenate([[t0], times]))
    k = sc.per_cm
    drift = np.cumsum(rng.normal(0.0, np.sqrt(2 * DRIFT_CM2_S * dt)[:, None] * k, (times.size, 2)), axis=0)
    n_ms = rng.poisson(MICROSACCADE_RATE_HZ * (times[-1] - t0))
    ms_t = rng.uniform(t0, times[-1], n_ms)
    amp = np.deg2rad(rng.lognormal(np.log(MICROSACCADE_MEDIAN_DEG), MICROSACCADE_SIGMA_LOG, n_ms)) * sc.per_rad
    ang = rng.uniform(0, 2 * np.pi, n_ms)
    steps = np.stack([amp * np.cos(ang), amp * np.sin(ang)], axis=1)
    ms = np.array([steps[ms_t <= t].sum(axis=0) for t in times]) if n_ms else np.zeros((times.size, 2))
    return drift + ms


def tracker_error(rng: np.random.Generator, eye: np.ndarray, per_cm: float, noise: NoiseModel) -> np.ndarray:
    """Measured gaze (N, 2) of one window: ``eye`` (N, 2, plane units) + one bias + per-sample noise.

    Draws, in order: the bias magnitude (only when ``bias_mean`` is not 0) and direction, the
    white noise, then (``ring`` models) the per-sample magnitudes and directions.
    """
    mag = abs(rng.normal(noise.bias_mean, noise.bias_sd)) if noise.bias_mean else 0.0
    ang = rng.uniform(0, 2 * np.pi)
    bias = mag * np.array([np.cos(ang), np.sin(ang)]) * per_cm
    gaze = eye + bias + rng.normal(0.0, noise.white * per_cm, eye.shape)
    if noise.ring is not None:
        mag = np.abs(rng.normal(*noise.ring, eye.shape[0])) * per_cm
        ang = rng.uniform(0, 2 * np.pi, eye.shape[0])
        gaze = gaze + np.stack([mag * np.cos(ang), mag * np.sin(ang)], axis=1)
    return gaze
