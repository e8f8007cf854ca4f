// Sampling sequences and hemisphere mappings shared by the ray-traced AO (C++, through
// chiaro/ao/sampling.h) and the GPU AO passes (GLSL). 32-bit unsigned arithmetic wraps the
// same way in both languages, so a sequence is bit-identical on CPU and GPU.
#ifndef CHIARO_SAMPLING_GLSL
#define CHIARO_SAMPLING_GLSL

// PCG-based 32-bit hash (Jarzynski & Olano 2020, "Hash Functions for GPU Rendering"):
// full avalanche, cheap; used to derive per-point seeds.
CHIARO_FN uint hashPcg(uint v) {
    uint state = v * 747796405u + 2891336453u;
    uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

// Two values hashed into one seed.
CHIARO_FN uint hashCombine(uint a, uint b) {
    return hashPcg(a ^ (hashPcg(b) + 0x9e3779b9u + (a << 6u) + (a >> 2u)));
}

// Sobol's (0,2)-sequence, 32-bit fractions. Dimension 0 is the van der Corput radical
// inverse (the bits of i reversed); dimension 1 multiplies i by the generator matrix
// with direction numbers v_k = v_{k-1} ^ (v_{k-1} >> 1) (Kollig & Keller 2002).
CHIARO_FN uint sobolDim0(uint i) {
    return bitfieldReverse(i);
}
CHIARO_FN uint sobolDim1(uint i) {
    uint r = 0u;
    for (uint v = 0x80000000u; i != 0u; i >>= 1u) { // as many steps as i has bits
        if ((i & 1u) != 0u) r ^= v;
        v ^= v >> 1u;
    }
    return r;
}

// Owen scrambling by hashing (Burley 2020, "Practical Hash-based Owen Scrambling"): the
// Laine-Karras permutation acts on bit-reversed values, so each bit of the fraction is
// flipped depending only on the bits above it — a nested uniform scramble. Keeps the
// sequence's stratification (every power-of-two prefix is still a (0,m,2)-net) while
// decorrelating points that use different seeds.
CHIARO_FN uint laineKarrasPermutation(uint x, uint seed) {
    x += seed;
    x ^= x * 0x6c50b47cu;
    x ^= x * 0xb82f1e52u;
    x ^= x * 0xc7afe638u;
    x ^= x * 0x8d22f6e6u;
    return x;
}
CHIARO_FN uint owenScramble(uint x, uint seed) {
    return bitfieldReverse(laineKarrasPermutation(bitfieldReverse(x), seed));
}

// A 32-bit fraction as a float in [0, 1): the top 24 bits, so 1.0 is never produced.
// Converted through int (the 24 bits fit): x86 has no vector unsigned-to-float before
// AVX-512, and GCC will not vectorise a loop that needs one.
CHIARO_FN float uintToUnitFloat(uint x) {
    return float(int(x >> 8u)) * (1.0f / 16777216.0f);
}

// Per-dimension scramble seeds of one point: computed once per point, not per sample.
CHIARO_FN uvec2 sobolSeeds(uint seed) {
    return uvec2(hashCombine(seed, 0x68bc21ebu), hashCombine(seed, 0x02e5be93u));
}

// Sample i of the Owen-scrambled Sobol sequence for one point, in [0,1)^2, given
// bitfieldReverse(sobolDim1(i)) (the same for every point, so callers may tabulate it).
// Dimension 0 is the radical inverse, whose Owen scramble reduces to one Laine-Karras
// permutation of i.
CHIARO_FN vec2 scrambledSobol2Reversed(uint i, uint reversedDim1, uvec2 seeds) {
    return vec2(uintToUnitFloat(bitfieldReverse(laineKarrasPermutation(i, seeds.x))),
                uintToUnitFloat(bitfieldReverse(laineKarrasPermutation(reversedDim1, seeds.y))));
}
CHIARO_FN vec2 scrambledSobol2(uint i, uvec2 seeds) {
    return scrambledSobol2Reversed(i, bitfieldReverse(sobolDim1(i)), seeds);
}

// Independent uniform sample i for one seed (the baseline the tests compare against).
CHIARO_FN vec2 random2(uint i, uint seed) {
    uint a = hashCombine(seed, 2u * i);
    uint b = hashCombine(seed, 2u * i + 1u);
    return vec2(uintToUnitFloat(a), uintToUnitFloat(b));
}

// sin and cos on [-pi/4, pi/4] by their Taylor series to x^7 and x^8 (errors below 3.2e-7
// and 2.5e-8): the concentric map below needs no other range, and unlike a libm call the
// polynomial keeps the caller's sample loop free of calls.
CHIARO_FN float sinQuarterPi(float x) {
    float x2 = x * x;
    return x * (1.0f + x2 * (-1.0f / 6.0f + x2 * (1.0f / 120.0f + x2 * (-1.0f / 5040.0f))));
}
CHIARO_FN float cosQuarterPi(float x) {
    float x2 = x * x;
    return 1.0f + x2 * (-0.5f + x2 * (1.0f / 24.0f + x2 * (-1.0f / 720.0f + x2 * (1.0f / 40320.0f))));
}

// Shirley & Chiu 1997 concentric map of the unit square onto the unit disk: keeps
// strata compact, unlike the polar map, so low-discrepancy points stay well spread.
// With t = b/a (|a| > |b|) the angle is (pi/4) t; otherwise it is pi/2 - (pi/4)(a/b),
// whose cosine and sine are the sine and cosine of (pi/4)(a/b).
CHIARO_FN vec2 concentricDisk(vec2 u) {
    float a = 2.0f * u.x - 1.0f;
    float b = 2.0f * u.y - 1.0f;
    bool major = abs(a) > abs(b);
    float r = major ? a : b;
    // The centre (r = 0) maps to 0 without a branch, so loops over samples vectorise.
    float x = 0.785398163f * (major ? b : a) / (r == 0.0f ? 1.0f : r);
    float c = cosQuarterPi(x);
    float s = sinQuarterPi(x);
    return major ? vec2(r * c, r * s) : vec2(r * s, r * c);
}

// Malley's method: a point of the disk lifted to the hemisphere around +z is distributed
// with density cos(theta)/pi. Each such direction carries the same weight in the AO
// integral A = (1/pi) * integral of V(w) cos(theta) dw.
CHIARO_FN vec3 cosineHemisphere(vec2 u) {
    vec2 d = concentricDisk(u);
    float z = sqrt(max(0.0f, 1.0f - d.x * d.x - d.y * d.y));
    return vec3(d.x, d.y, z);
}

// Orthonormal frame whose third column is the unit vector n, without a branch on a
// "not parallel" helper axis (Duff et al. 2017, "Building an Orthonormal Basis, Revisited").
CHIARO_FN mat3 frameAround(vec3 n) {
    float s = n.z >= 0.0f ? 1.0f : -1.0f;
    float a = -1.0f / (s + n.z);
    float b = n.x * n.y * a;
    return mat3(vec3(1.0f + s * n.x * n.x * a, s * b, -s * n.x), vec3(b, s + n.y * n.y * a, -n.y), n);
}

#endif
