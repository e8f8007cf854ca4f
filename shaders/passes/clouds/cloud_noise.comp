// The clouds' noise, generated once at start-up (Schneider 2015): tiling textures, every
// noise periodic over the texture so that it repeats without a seam.
//   base (64³ RGBA8):   R Perlin–Worley (Perlin fBm dilated by Worley fBm: billowy blobs),
//                       GBA Worley fBm at 1×, 2× and 4× the R channel's cells;
//   detail (32³ RGBA8): RGB Worley fBm at three frequencies (erodes the edges);
//   weather (CLOUD_WEATHER, 256² RGBA8): R the coverage field (Perlin fBm), G the cloud type
//                       (0 stratus .. 1 cumulus, a lower-frequency Perlin fBm).
// Worley's noise is inverted (1 at its feature points), as the remaps expect.
layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;

#ifdef CLOUD_WEATHER
layout(rgba8, binding = 0) uniform writeonly image2D uOut;
#else
layout(rgba8, binding = 0) uniform writeonly image3D uOut;
#endif
layout(location = 0) uniform int uBaseCells; // the coarsest noise's cells across the tile
layout(location = 1) uniform uint uSeed;

// Jarzynski & Olano 2020's PCG hash: three independent 32-bit values from a lattice point.
uvec3 pcg3d(uvec3 v) {
    v = v * 1664525u + 1013904223u;
    v.x += v.y * v.z;
    v.y += v.z * v.x;
    v.z += v.x * v.y;
    v ^= v >> 16u;
    v.x += v.y * v.z;
    v.y += v.z * v.x;
    v.z += v.x * v.y;
    return v;
}

// A lattice point's three uniform values in [0, 1), the lattice wrapped to `period` cells.
vec3 latticeHash(ivec3 c, int period, uint salt) {
    uvec3 w = uvec3((c % period + period) % period);
    return vec3(pcg3d(w + uvec3(uSeed, salt, uSeed ^ salt)) >> 8u) / 16777216.0f;
}

// Perlin's gradient noise (improved: quintic fade), periodic over `period` cells, about −1..1.
float perlin(vec3 p, int period, uint salt) {
    ivec3 i = ivec3(floor(p));
    vec3 f = p - vec3(i);
    vec3 u = f * f * f * (f * (f * 6.0f - 15.0f) + 10.0f);
    float v[8];
    for (int k = 0; k < 8; ++k) {
        ivec3 o = ivec3(k & 1, (k >> 1) & 1, k >> 2);
        vec3 g = normalize(latticeHash(i + o, period, salt) * 2.0f - 1.0f + 1e-6f);
        v[k] = dot(g, f - vec3(o));
    }
    float x00 = mix(v[0], v[1], u.x), x10 = mix(v[2], v[3], u.x);
    float x01 = mix(v[4], v[5], u.x), x11 = mix(v[6], v[7], u.x);
    return mix(mix(x00, x10, u.y), mix(x01, x11, u.y), u.z) * 1.5f;
}

// Worley's cellular noise, inverted: 1 − the distance to the nearest feature point (one per
// cell, wrapped to `period` cells), in cells, clamped to 0..1.
float worley(vec3 p, int period, uint salt) {
    ivec3 i = ivec3(floor(p));
    vec3 f = p - vec3(i);
    float d2 = 1e9f;
    for (int z = -1; z <= 1; ++z)
        for (int y = -1; y <= 1; ++y)
            for (int x = -1; x <= 1; ++x) {
                ivec3 o = ivec3(x, y, z);
                vec3 d = vec3(o) + latticeHash(i + o, period, salt) - f;
                d2 = min(d2, dot(d, d));
            }
    return 1.0f - clamp(sqrt(d2), 0.0f, 1.0f);
}

// Three octaves (cells ×1, ×2, ×4), weighted 0.625, 0.25, 0.125 (Schneider's fBm).
float worleyFbm(vec3 t, int cells, uint salt) {
    return 0.625f * worley(t * float(cells), cells, salt) +
           0.25f * worley(t * float(2 * cells), 2 * cells, salt + 1u) +
           0.125f * worley(t * float(4 * cells), 4 * cells, salt + 2u);
}

float perlinFbm(vec3 t, int cells, uint salt) {
    float sum = 0.0f, amplitude = 0.5f;
    for (int k = 0; k < 4; ++k) {
        int c = cells << k;
        sum += amplitude * perlin(t * float(c), c, salt + uint(k));
        amplitude *= 0.5f;
    }
    return sum / 0.9375f; // the amplitudes' sum: about −1..1 still
}

void main() {
    ivec3 g = ivec3(gl_GlobalInvocationID);
#ifdef CLOUD_WEATHER
    ivec2 size = imageSize(uOut);
    if (any(greaterThanEqual(g.xy, size))) return;
    vec3 t = vec3((vec2(g.xy) + 0.5f) / vec2(size), 0.0f); // z: one lattice plane
    float coverage = clamp(0.5f + 0.7f * perlinFbm(t, uBaseCells, 11u), 0.0f, 1.0f);
    float type = clamp(0.5f + 0.9f * perlinFbm(t, max(uBaseCells / 2, 1), 23u), 0.0f, 1.0f);
    imageStore(uOut, g.xy, vec4(coverage, type, 0.0f, 1.0f));
#else
    ivec3 size = imageSize(uOut);
    if (any(greaterThanEqual(g, size))) return;
    vec3 t = (vec3(g) + 0.5f) / vec3(size); // 0..1 over the tile
#ifdef CLOUD_DETAIL
    vec4 o = vec4(worleyFbm(t, uBaseCells, 41u), worleyFbm(t, 2 * uBaseCells, 47u),
                  worleyFbm(t, 4 * uBaseCells, 53u), 1.0f);
#else
    float w = worleyFbm(t, uBaseCells, 5u);
    float p = clamp(0.5f + 0.5f * perlinFbm(t, uBaseCells, 7u), 0.0f, 1.0f);
    float pw = w + p * (1.0f - w); // remap(p, 0, 1, w, 1)
    vec4 o = vec4(pw, worleyFbm(t, uBaseCells, 13u), worleyFbm(t, 2 * uBaseCells, 17u),
                  worleyFbm(t, 4 * uBaseCells, 19u));
#endif
    imageStore(uOut, g, o);
#endif
}
