"""Coefficients and error bounds of the polynomials in `trig.rs`.

Usage: python3 src/spline/trig_coefficients.py   (needs mpmath)

Each kernel is `x + x³ P(x²)` (sin, atan) or `1 − x²/2 + x⁴ P(x²)` (cos) on a reduced
interval. P is the Chebyshev interpolant (mpmath.chebyfit, near-minimax) of the exact
remainder in the variable y = x², computed at 60 digits; its coefficients are then rounded
to f64 and the *rounded* polynomial is compared with the exact function (60 digits) on a
dense grid, which gives the approximation error quoted in `trig.rs` (rounding of the f64
evaluation comes on top, see there).
"""

import mpmath as mp

mp.mp.dps = 60
GRID = 20000


def f64(x):
    return float(x)


def fit(g, ymax, degree):
    coeffs, _ = mp.chebyfit(g, [mp.mpf(0), ymax], degree + 1, error=True)
    # chebyfit returns the highest power first.
    return [f64(c) for c in reversed(coeffs)]


def horner(cs, y):
    acc = mp.mpf(0)
    for c in reversed(cs):
        acc = acc * y + mp.mpf(c)
    return acc


def report(name, cs, exact, approx, xmax):
    worst = mp.mpf(0)
    for i in range(1, GRID + 1):
        x = xmax * i / GRID
        e = abs(approx(cs, x) / exact(x) - 1)
        worst = max(worst, e)
    print(f"{name}: degree {len(cs) - 1} in x², max relative error {mp.nstr(worst, 3)}"
          f" on (0, {mp.nstr(xmax, 6)}]")
    for c in cs:
        print(f"    {c!r},")


def main():
    pi4 = mp.pi / 4
    t8 = mp.tan(mp.pi / 8)

    s = fit(lambda y: (mp.sin(mp.sqrt(y)) - mp.sqrt(y)) / (y * mp.sqrt(y)), pi4**2, 5)
    report("sin", s, mp.sin, lambda cs, x: x + x**3 * horner(cs, x * x), pi4)

    c = fit(lambda y: (mp.cos(mp.sqrt(y)) - 1 + y / 2) / (y * y), pi4**2, 5)
    report("cos", c, mp.cos, lambda cs, x: 1 - x * x / 2 + x**4 * horner(cs, x * x), pi4)

    a = fit(lambda y: (mp.atan(mp.sqrt(y)) - mp.sqrt(y)) / (y * mp.sqrt(y)), t8**2, 10)
    report("atan", a, mp.atan, lambda cs, x: x + x**3 * horner(cs, x * x), t8)


if __name__ == "__main__":
    main()
