"""Realised coherence of the left and right wheel tracks of a full car on an ISO 8608 road.

The roads the engine feeds to the front-left and front-right wheels (``road_height_1`` and
``road_height_2``) are compared, over an ensemble of road seeds, with the isotropic coherence
γ(n) = a K₁(a), a = 2π n B, of Dodds & Robson for waviness w = 2 and track width B = c + d,
evaluated with scipy's Bessel function: an implementation independent of ours.

A harmonic road is a sum of deterministic cosines, so the coherence is an ensemble property:
cross- and auto-spectra are averaged over seeds (and the frequency bins of a band) before the
ratio |S_LR|² / (S_LL S_RR) is taken.
"""

from __future__ import annotations

import numpy as np
import pytest

import susp

scipy_signal = pytest.importorskip("scipy.signal")
scipy_special = pytest.importorskip("scipy.special")

SPEED = 20.0  # m/s
RATE = 100.0  # Hz, the logged road samples
TRACK = 3.0  # m: c + d of the ifac-2008 preset
SEEDS = 16


def scenario(tracks: str, seed: int) -> dict[str, object]:
    return {
        "name": "tracks",
        "sim": {"duration": 100.0, "dt": 0.01, "log_rate": RATE},
        "vehicle": {"model": "full-car"},
        "road": {"kind": "iso8608", "class": "C", "speed": SPEED, "seed": seed, "tracks": tracks},
    }


def band_coherence(tracks: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Spatial band centres (cycles/m), the ensemble coherence per band, and the PSD-weighted
    γ² expected in each band."""
    s_lr = s_ll = s_rr = None
    for seed in range(SEEDS):
        sig = susp.run(scenario(tracks, seed)).signals
        left, right = sig["road_height_1"], sig["road_height_2"]
        f, lr = scipy_signal.csd(left, right, fs=RATE, nperseg=4096)
        _, ll = scipy_signal.welch(left, fs=RATE, nperseg=4096)
        _, rr = scipy_signal.welch(right, fs=RATE, nperseg=4096)
        s_lr = lr if s_lr is None else s_lr + lr
        s_ll = ll if s_ll is None else s_ll + ll
        s_rr = rr if s_rr is None else s_rr + rr
    assert s_lr is not None and s_ll is not None and s_rr is not None
    n = f / SPEED
    edges = 0.02 * 2.0 ** (np.arange(0, 11) / 2.0)  # half-octave bands, 0.02 to 0.64 cycles/m
    centres, measured, expected = [], [], []
    for lo, hi in zip(edges[:-1], edges[1:]):
        sel = (n >= lo) & (n < hi)
        centres.append(np.sqrt(lo * hi))
        measured.append(abs(s_lr[sel].sum()) ** 2 / (s_ll[sel].sum() * s_rr[sel].sum()))
        a = 2.0 * np.pi * n[sel] * TRACK
        gamma = a * scipy_special.k1(a)
        # The band's cross-power is Σ γ G_d over Σ G_d (G_d ∝ n⁻²).
        weight = n[sel] ** -2.0
        expected.append((gamma * weight).sum() ** 2 / weight.sum() ** 2)
    return np.array(centres), np.array(measured), np.array(expected)


def test_isotropic_tracks_realise_the_isotropic_coherence() -> None:
    centres, measured, expected = band_coherence("isotropic")
    # The long waves are strongly coherent, the short ones not: the test spans both.
    assert expected[0] > 0.5 and expected[-1] < 0.01
    for n, m, e in zip(centres, measured, expected):
        assert abs(m - e) < 0.08, f"n = {n:.3f} cycles/m: coherence {m:.3f}, isotropic model {e:.3f}"


def test_independent_tracks_are_incoherent_and_identical_ones_fully_coherent() -> None:
    _, measured, _ = band_coherence("independent")
    assert np.all(measured < 0.08), measured
    sig = susp.run(scenario("identical", 0)).signals
    np.testing.assert_array_equal(sig["road_height_1"], sig["road_height_2"])
