import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from cgkit.signal.alias import alias_frequency, nyquist_frequency, satisfies_nyquist
from cgkit.signal.sampling import sample_positions


def _fft_peak(values, fs):
    """Signed frequency of the largest DFT bin of complex samples at rate fs."""
    X = np.fft.fft(values)
    f = np.fft.fftfreq(len(values), d=1.0 / fs)
    return f[np.argmax(np.abs(X))], np.abs(X).max() / len(values)


def test_alias_frequency_known_values():
    assert alias_frequency(3.0, 10.0) == 3.0
    assert alias_frequency(7.0, 10.0) == 3.0
    assert alias_frequency(7.0, 10.0, signed=True) == -3.0
    assert alias_frequency(13.0, 10.0, signed=True) == 3.0
    assert alias_frequency(-3.0, 10.0) == 3.0
    assert alias_frequency(-3.0, 10.0, signed=True) == -3.0


def test_alias_at_multiples_of_fs_is_dc():
    for k in (-3, -1, 1, 2, 5):
        assert alias_frequency(k * 10.0, 10.0) == 0.0
        assert alias_frequency(k * 2.5, 2.5, signed=True) == 0.0


def test_alias_at_half_fs_stays_at_nyquist():
    assert alias_frequency(5.0, 10.0) == 5.0
    assert alias_frequency(5.0, 10.0, signed=True) == -5.0   # [-fs/2, fs/2)
    assert alias_frequency(-5.0, 10.0, signed=True) == -5.0
    assert alias_frequency(0.3, 0.6) == pytest.approx(0.3)
    assert not satisfies_nyquist(5.0, 10.0)
    assert satisfies_nyquist(4.999, 10.0)
    assert nyquist_frequency(0.6) == 0.3


def test_nyquist_frequency_cosine_samples_to_zero_at_pixel_centers():
    # at f = fs/2 the pixel-center samples of cos(2 pi f t + phi) are (-1)^(n+1) sin(phi)
    fs, n = 8.0, 16
    t = sample_positions(n, rate=fs)
    for phi in (0.0, 0.4, 1.3):
        s = np.cos(2 * np.pi * (fs / 2) * t + phi)
        np.testing.assert_allclose(s, (-1.0) ** (np.arange(n) + 1) * np.sin(phi), atol=1e-12)


def test_alias_vectorized_and_broadcasts():
    f = np.array([[1.0, 6.0, 11.0]])
    fs = np.array([[10.0], [4.0]])
    out = alias_frequency(f, fs)
    assert out.shape == (2, 3)
    np.testing.assert_allclose(out, [[1, 4, 1], [1, 2, 1]])
    np.testing.assert_array_equal(satisfies_nyquist(f, fs), [[True, False, False],
                                                            [True, False, False]])


@settings(deadline=None, max_examples=200)
@given(fs=st.floats(0.37, 97.3), m=st.integers(-40, 40), k=st.integers(-6, 6),
       n=st.sampled_from([64, 81, 100, 128]), phase=st.floats(0, 6.28))
def test_alias_frequency_matches_fft_of_sampled_exponential(fs, m, k, n, phase):
    # f on a DFT bin (plus any multiple of fs): the FFT peak is exactly one bin
    f = m * fs / n + k * fs
    t = sample_positions(n, rate=fs)
    peak, amp = _fft_peak(np.exp(1j * (2 * np.pi * f * t + phase)), fs)
    expect = alias_frequency(f, fs, signed=True)
    # fftfreq puts the Nyquist bin at -fs/2, matching the signed range [-fs/2, fs/2);
    # at that boundary rounding in f itself may land on either end, so compare mod fs
    d = (peak - expect) % fs
    assert min(d, fs - d) <= 1e-9 * fs
    assert -fs / 2 <= expect < fs / 2
    assert amp == pytest.approx(1.0, abs=1e-9)
    assert satisfies_nyquist(f, fs) == (abs(f) < fs / 2)


@settings(deadline=None, max_examples=150)
@given(fs=st.floats(1.1, 50.0), r=st.floats(-5.0, 5.0), n=st.sampled_from([512, 1000]))
def test_alias_frequency_matches_fft_of_sampled_cosine_off_bin(fs, r, n):
    # arbitrary real frequencies: the cosine's FFT peak lies within one bin of |alias|
    f = r * fs
    t = sample_positions(n, rate=fs)
    X = np.abs(np.fft.rfft(np.cos(2 * np.pi * f * t + 0.3)))
    freqs = np.fft.rfftfreq(n, d=1.0 / fs)
    fa = alias_frequency(f, fs)
    if X.max() < 1e-6 * n:  # the cosine at exactly fs/2 with this phase is still visible
        pytest.skip("no energy")
    assert abs(freqs[np.argmax(X)] - fa) <= fs / n + 1e-9


def test_alias_exactly_half_and_full_rate_against_fft():
    fs, n = 10.0, 40
    t = sample_positions(n, rate=fs)
    # f = fs: every sample equals cos(pi + 0.7): DC only
    s = np.cos(2 * np.pi * fs * t + 0.7)
    X = np.abs(np.fft.rfft(s))
    assert np.argmax(X) == 0 and alias_frequency(fs, fs) == 0.0
    np.testing.assert_allclose(X[1:], 0, atol=1e-9)
    # f = fs/2: only the Nyquist bin
    s = np.cos(2 * np.pi * (fs / 2) * t + 0.7)
    X = np.abs(np.fft.rfft(s))
    assert np.argmax(X) == n // 2 and alias_frequency(fs / 2, fs) == fs / 2


def test_alias_frequency_rejects_nonpositive_rate():
    with pytest.raises(ValueError, match="fs"):
        alias_frequency(1.0, 0.0)
    with pytest.raises(ValueError, match="fs"):
        satisfies_nyquist(1.0, -2.0)


def test_alias_frequency_rejects_nonfinite():
    with pytest.raises(ValueError, match="`f`"):
        alias_frequency(np.inf, 1.0)
    with pytest.raises(TypeError, match="`f`"):
        alias_frequency("x", 1.0)
