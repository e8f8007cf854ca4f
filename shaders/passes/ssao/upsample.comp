// Half-resolution AO to full resolution, depth-aware (joint bilateral upsampling, Kopf et
// al. 2007): the four nearest half-resolution samples, bilinear weights times a depth
// similarity, so AO does not bleed across silhouettes; where no neighbour shares the
// pixel's depth the closest in depth wins.
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D uLow;   // half-resolution AO; its texel q was computed at 2q
layout(binding = 1) uniform sampler2D uDepth; // full-resolution linear depth
layout(binding = 0, r16f) uniform writeonly image2D uOut;

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(uOut);
    if (p.x >= size.x || p.y >= size.y) return;
    ivec2 lowSize = textureSize(uLow, 0);
    float z = texelFetch(uDepth, p, 0).r;
    vec2 u = vec2(p) * 0.5f; // p's centre in the half-resolution sample grid
    ivec2 q0 = ivec2(floor(u));
    vec2 f = u - vec2(q0);
    float sum = 0.0f, weight = 0.0f, best = 1.0f, bestDz = 3.4e38f;
    for (int i = 0; i < 4; ++i) {
        ivec2 o = ivec2(i & 1, i >> 1);
        ivec2 q = clamp(q0 + o, ivec2(0), lowSize - 1);
        float zq = texelFetch(uDepth, min(2 * q, size - 1), 0).r;
        float ao = texelFetch(uLow, q, 0).r;
        float dz = abs(zq - z) / z;
        float wb = (o.x == 1 ? f.x : 1.0f - f.x) * (o.y == 1 ? f.y : 1.0f - f.y);
        float w = wb * exp(-(dz * dz) / (0.02f * 0.02f));
        sum += w * ao;
        weight += w;
        if (dz < bestDz) {
            bestDz = dz;
            best = ao;
        }
    }
    imageStore(uOut, p, vec4(weight > 1e-4f ? sum / weight : best, 0.0f, 0.0f, 0.0f));
}
