// Dithering before quantisation, shared by the CPU encoder (chiaro/io/encode.h) and the GPU
// tone-mapping pass: a threshold in [0, 1) per pixel, added as (t − ½) of one code before
// rounding, so the mean of a flat field is its true value. The kinds are chiaro::Dither's:
// none, ordered (Bayer 8×8, computed here) and blue noise (the 64×64 void-and-cluster tile
// of chiaro::blueNoise64(), a table on the CPU and a texture on the GPU).
#ifndef CHIARO_DITHER_GLSL
#define CHIARO_DITHER_GLSL

CHIARO_CONST int kDitherNone = 0;
CHIARO_CONST int kDitherOrdered = 1;   // Bayer 8×8
CHIARO_CONST int kDitherBlueNoise = 2; // void-and-cluster 64×64 tile

// Bayer 8×8 from the bit-interleaved, bit-reversed coordinates: (index + ½) / 64.
CHIARO_FN float bayer8(int x, int y) {
    uint ux = uint(x) & 7u;
    uint uy = uint(y) & 7u;
    uint v = ux ^ uy;
    uint b = ((v & 1u) << 5u) | ((uy & 1u) << 4u) | ((v & 2u) << 2u) | ((uy & 2u) << 1u) |
             ((v & 4u) >> 1u) | ((uy & 4u) >> 2u);
    return (float(b) + 0.5f) / 64.0f;
}



#endif
