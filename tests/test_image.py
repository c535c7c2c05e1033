import numpy as np
import pytest

from cgkit.image import buffer_to_image, linear_to_srgb, load_image, save_image, srgb_to_linear


def test_buffer_to_image_puts_top_row_first():
    buf = np.zeros((3, 2))
    buf[2] = 1.0  # y = 2 is the top row
    assert buffer_to_image(buf)[0].tolist() == [1.0, 1.0]


def test_srgb_round_trip_and_known_values():
    x = np.linspace(0, 1, 101)
    np.testing.assert_allclose(srgb_to_linear(linear_to_srgb(x)), x, atol=1e-12)
    assert linear_to_srgb(0.5) == pytest.approx(0.7353569830524495)
    assert linear_to_srgb(0.002) == pytest.approx(12.92 * 0.002)


def test_save_load_round_trip_keeps_orientation(tmp_path):
    buf = np.zeros((4, 5, 3))
    buf[0, 0] = [1, 0, 0]  # bottom-left red
    p = save_image(tmp_path / "a.png", buf)
    back = load_image(p)
    np.testing.assert_allclose(back, buf, atol=1e-12)
    import imageio.v3 as iio
    raw = iio.imread(p)
    assert raw[-1, 0].tolist() == [255, 0, 0]  # the file has the top row first


def test_save_image_rejects_bad_input_and_leaves_nothing(tmp_path):
    with pytest.raises(ValueError, match="`buffer` must be finite"):
        save_image(tmp_path / "x.png", np.full((2, 2), np.nan))
    with pytest.raises(ValueError, match="channels"):
        save_image(tmp_path / "x.png", np.zeros((2, 2, 5)))
    assert list(tmp_path.iterdir()) == []
    with pytest.raises(FileNotFoundError, match="`path` does not exist"):
        load_image(tmp_path / "missing.png")
