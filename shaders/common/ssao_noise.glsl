// Per-pixel noise for the screen-space AO estimators (shared by GLSL and C++): two numbers
// in [0, 1) that rotate a method's sample pattern and jitter its steps, so the banding of
// one fixed pattern becomes noise that the blur removes.
//   kind 0: a 4x4 tile of rotations (Crytek's rotation texture), in Bayer order, so a
//           4x4 box or the bilateral blur averages all 16 exactly
//   kind 1: interleaved gradient noise (Jimenez 2014)
//   kind 2: blue noise from a 64x64 tile, whose two values the caller fetches
// `frame` > 0 shifts the values along Roberts' R2 sequence: temporal accumulation and the
// converged still mode average different patterns.
#ifndef CHIARO_SSAO_NOISE_GLSL
#define CHIARO_SSAO_NOISE_GLSL

CHIARO_CONST int kNoiseTile4x4 = 0;
CHIARO_CONST int kNoiseInterleavedGradient = 1;
CHIARO_CONST int kNoiseBlue = 2;

// The 4x4 Bayer matrix entry (0..15) of pixel (x, y): bits of (x ^ y) and y interleaved.
CHIARO_FN uint bayer4(uint x, uint y) {
    uint a = (x ^ y) & 3u, b = y & 3u;
    return ((a & 1u) << 3u) | ((b & 1u) << 2u) | ((a & 2u)) | ((b & 2u) >> 1u);
}

CHIARO_FN float interleavedGradientNoise(vec2 p) {
    return fract(52.9829189f * fract(0.06711056f * p.x + 0.00583715f * p.y));
}

// `texel`: the pixel's integer coordinates; `blue`: the blue-noise tile's two values at it
// (ignored by the other kinds).
CHIARO_FN vec2 ssaoNoise(int kind, uvec2 texel, vec2 blue, int frame) {
    vec2 v;
    if (kind == kNoiseTile4x4) {
        v = vec2((float(bayer4(texel.x, texel.y)) + 0.5f) / 16.0f,
                 (float(bayer4(texel.x + 2u, texel.y + 1u)) + 0.5f) / 16.0f);
    } else if (kind == kNoiseInterleavedGradient) {
        vec2 p = vec2(float(texel.x), float(texel.y));
        v = vec2(interleavedGradientNoise(p), interleavedGradientNoise(vec2(p.y, p.x) + 17.0f));
    } else {
        v = blue;
    }
    float f = float(frame);
    return fract(v + vec2(f * 0.754877666f, f * 0.569840291f));
}

#endif
