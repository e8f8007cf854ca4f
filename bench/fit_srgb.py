#!/usr/bin/env python3
"""Fits the sRGB OETF's power segment, 1.055 x^(1/2.4) - 0.055 on [0.0031308, 1], as a
polynomial in u = x^(1/4) (least squares on Chebyshev nodes), and prints the coefficients
and the maximum error in 8- and 16-bit codes. The encoder in src/chiaro/io/encode_kernels.cpp
uses the degree-6 fit (for 16-bit and dithered codes; 8-bit undithered is exact). Pure Python: no numpy needed."""
import math


def fit(degree, f, a, b, nodes=2000):
    xs = [a + (b - a) * (0.5 - 0.5 * math.cos(math.pi * (i + 0.5) / nodes)) for i in range(nodes)]
    m = degree + 1
    A = [[0.0] * m for _ in range(m)]
    B = [0.0] * m
    for x in xs:
        y, p = f(x), [x**k for k in range(m)]
        for i in range(m):
            B[i] += p[i] * y
            for j in range(m):
                A[i][j] += p[i] * p[j]
    for i in range(m):  # Gaussian elimination with partial pivoting
        piv = max(range(i, m), key=lambda r: abs(A[r][i]))
        A[i], A[piv], B[i], B[piv] = A[piv], A[i], B[piv], B[i]
        for r in range(i + 1, m):
            c = A[r][i] / A[i][i]
            for k in range(i, m):
                A[r][k] -= c * A[i][k]
            B[r] -= c * B[i]
    c = [0.0] * m
    for i in reversed(range(m)):
        c[i] = (B[i] - sum(A[i][k] * c[k] for k in range(i + 1, m))) / A[i][i]
    grid = [a + (b - a) * i / 20000 for i in range(20001)]
    err = max(abs(sum(c[k] * x**k for k in range(m)) - f(x)) for x in grid)
    return c, err


if __name__ == "__main__":
    g = lambda u: 1.055 * u ** (4 / 2.4) - 0.055
    for degree in (4, 5, 6):
        c, e = fit(degree, g, 0.0031308**0.25, 1.0)
        print(f"degree {degree}: max error {e * 255:.2g} (8-bit codes), {e * 65535:.2g} (16-bit)")
        print("  " + ", ".join(f"{v:.10g}" for v in c))
