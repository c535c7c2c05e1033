"""The course's three filtered pictures: blur, edges, blurred edges.

Filtering out high frequencies blurs the image, filtering out low frequencies
keeps its edges, filtering out both keeps blurred edges. This script filters a
photograph (scikit-image's bundled "camera") in the frequency domain and writes
each result next to its log-magnitude spectrum.

Run: ``python demos/frequency_filtering.py [--size N] [--kind gaussian|ideal|butterworth]
[--out DIR]``; writes ``original.png``, ``blur.png``, ``edges.png``,
``blurred_edges.png`` and a ``*_spectrum.png`` for each into DIR (default
``demo_output/frequency_filtering``).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import imageio.v3 as iio
import numpy as np
from skimage import data
from skimage.transform import resize

from cgkit.signal.frequency_filter import bandpass, highpass, lowpass
from cgkit.signal.spectrum import spectrum_image


def _to_u8(a: np.ndarray) -> np.ndarray:
    return (np.clip(a, 0.0, 1.0) * 255.0 + 0.5).astype(np.uint8)


def filtered_pictures(image: np.ndarray, *, kind: str = "gaussian", low: float = 0.02,
                      high: float = 0.08) -> dict:
    """The three pictures for a grayscale image in [0, 1], keyed by name, plus the original."""
    return {
        "original": image,
        "blur": lowpass(image, high, kind=kind),            # high frequencies removed
        "edges": highpass(image, low, kind=kind),           # low frequencies removed
        "blurred_edges": bandpass(image, low, high, kind=kind),  # both removed
    }


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=int, default=512)
    ap.add_argument("--kind", default="gaussian", choices=["gaussian", "ideal", "butterworth"])
    ap.add_argument("--out", default="demo_output/frequency_filtering")
    args = ap.parse_args(argv)
    img = data.camera().astype(np.float64) / 255.0
    if args.size != img.shape[0]:
        img = resize(img, (args.size, args.size), anti_aliasing=True)
    pics = filtered_pictures(img, kind=args.kind)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    for name, pic in pics.items():
        # edge images are signed around 0: show them around mid-gray
        shown = pic if name in ("original", "blur") else 0.5 + 2.0 * pic
        iio.imwrite(out / f"{name}.png", _to_u8(shown))
        # the photo is in file order (top row first), and so is its spectrum; the
        # values are a visualization, written as display values (no sRGB encode)
        iio.imwrite(out / f"{name}_spectrum.png", _to_u8(spectrum_image(pic)))
    print(f"wrote {len(pics) * 2} images to {out}")
    return pics


if __name__ == "__main__":
    main()
