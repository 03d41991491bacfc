"""tools/flow_margin.py: the stopped-flow rule replayed on a recorded (time, strain) series."""
import numpy as np

import flow_margin


def test_a_steady_flow_advances_as_expected():
    t = np.linspace(0, 100, 1001)
    ratio, *_ = flow_margin.least_advance(t, 0.05 * t, kn=1e4)
    assert abs(ratio - 1) < 1e-9


def test_a_flow_that_stops_comes_to_zero():
    t = np.linspace(0, 200, 2001)
    g = np.minimum(0.05 * t, 5.0)  # stops at time 100
    ratio, at_t, at_g, window = flow_margin.least_advance(t, g, kn=1e4)
    assert ratio <= flow_margin.FRACTION and at_g == 5.0
    assert abs(window - min(at_t / 2, 1 / (at_g / at_t))) < 1e-9  # half the elapsed time or one strain at the mean


def test_a_slow_spell_is_a_fraction_of_the_expected():
    t = np.linspace(0, 200, 20001)
    g = np.where(t < 100, 0.05 * t, 5 + 0.005 * (t - 100))  # ten times slower after time 100
    ratio, *_ = flow_margin.least_advance(t, g, kn=1e4)
    assert 0.09 < ratio < 0.2


def test_too_short_a_series_is_not_judged():
    assert flow_margin.least_advance([0, 1e-5], [0, 1e-6], kn=1e4) is None
