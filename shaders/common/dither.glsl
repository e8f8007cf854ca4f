// Dithering before quantisation, shared by the CPU encoder (chiaro/io/encode.h) and the GPU
// tone-mapping pass: a threshold in [0, 1) per pixel, added as (t − ½) of one code before
// rounding, so the mean of a flat field is its true value.
#ifndef CHIARO_DITHER_GLSL
#define CHIARO_DITHER_GLSL

CHIARO_CONST int kDitherNone = 0;
CHIARO_CONST int kDitherOrdered = 1;  // Bayer 8×8
CHIARO_CONST int kDitherNoise = 2;    // Jimenez 2014's interleaved gradient noise

// Bayer 8×8 from the bit-interleaved, bit-reversed coordinates: (index + ½) / 64.
CHIARO_FN float bayer8(int x, int y) {
    uint ux = uint(x) & 7u;
    uint uy = uint(y) & 7u;
    uint v = ux ^ uy;
    uint b = ((v & 1u) << 5u) | ((uy & 1u) << 4u) | ((v & 2u) << 2u) | ((uy & 2u) << 1u) |
             ((v & 4u) >> 1u) | ((uy & 4u) >> 2u);
    return (float(b) + 0.5f) / 64.0f;
}

CHIARO_FN float interleavedGradientNoise(int x, int y) {
    return fract(52.9829189f * fract(0.06711056f * float(x) + 0.00583715f * float(y)));
}

CHIARO_FN float ditherThreshold(int kind, int x, int y) {
    if (kind == kDitherOrdered) return bayer8(x, y);
    if (kind == kDitherNoise) return interleavedGradientNoise(x, y);
    return 0.5f;
}

#endif
