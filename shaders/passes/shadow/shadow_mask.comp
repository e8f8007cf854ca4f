// Deferred shadowing: every shadowed light's visibility at every G-buffer pixel, from the
// shadow atlas, into the screen-space shadow mask (one 8-bit channel per light: lights 0..3
// in uMask0, 4..7 in uMask1) that the lighting pass multiplies each light's illuminance by.
//
// Bias. A map texel holds the depth at its centre; a receiver compared against it differs by
// the tilt of the surface across the texel, and by more across a filter's footprint. Three
// terms, each for one cause:
//   - the maps' slope-scaled raster offset (ShadowMapsPass): the quantisation within a texel;
//   - the normal offset: the receiver moves off its surface by w (1/4 + 1/2 sin θ), w the
//     world size of a texel at the receiver, θ the angle between the normal and the light,
//     so that the texel it reads lies over the surface it belongs to (Holbert 2011);
//   - the receiver-plane depth bias (Isidoro 2006): each filter tap at Δuv compares with the
//     depth the receiver's own tangent plane has there, z + (∂z/∂uv)·Δuv, the gradient found
//     by projecting two tangent steps into the view (exact for an orthographic view, first
//     order for a perspective one), its slope clamped at tan 80° (grazing light).
#include "common/lighting.glsl"
#include "common/ssao_noise.glsl"
#include "common/shadow_params.glsl"

layout(local_size_x = 8, local_size_y = 8) in;

layout(binding = 0) uniform sampler2D uDepth;
layout(binding = 1) uniform sampler2D uNormal;
layout(binding = 2) uniform sampler2DShadow uAtlas; // bilinear depth compare
layout(binding = 3) uniform sampler2D uAtlasDepth;   // the same texels, raw (PCSS's search)
layout(rgba8, binding = 0) uniform writeonly image2D uMask0;
layout(rgba8, binding = 1) uniform writeonly image2D uMask1;

layout(std430, binding = 0) readonly buffer Views { ShadowViewGpu views[]; };
layout(std430, binding = 1) readonly buffer Lights { ShadowLightGpu lights[]; };
layout(std140, binding = 0) uniform ShadowMaskBlock { ShadowMaskParams uMask; };
#include "common/shadow_lookup.glsl"

const int kFilterHard = 0, kFilterPcf = 1, kFilterPcss = 2;
const float kGoldenAngle = 2.39996323f;

vec3 viewPosition(vec2 uv, float depth) {
    vec4 p = uMask.invProjection * vec4(uv * 2.0f - 1.0f, depth * 2.0f - 1.0f, 1.0f);
    return p.xyz / p.w;
}

// Tap i of n on a Vogel (sunflower) disc of unit radius: even density, no clustering.
vec2 vogel(int i, int n, float turn) {
    float r = sqrt((float(i) + 0.5f) / float(n));
    float a = float(i) * kGoldenAngle + turn;
    return r * vec2(cos(a), sin(a));
}

// Linear light depth of a window depth in view v.
float linearDepth(ShadowViewGpu v, float z) {
    float n = v.texel.z, f = v.texel.w;
    if (v.texel.y < 0.5f) return n + z * (f - n);
    return 2.0f * n * f / (f + n - (2.0f * z - 1.0f) * (f - n));
}

// Visibility (1 lit) of world point p with normal n from light `light` through view v.
float viewVisibility(ShadowViewGpu v, ShadowLightGpu light, vec3 p, vec3 n, vec3 l, float turn) {
    float cosT = clamp(dot(n, l), 0.0f, 1.0f);
    float sinT = sqrt(1.0f - cosT * cosT);
    vec4 c0 = shadowProject(v, p);
    float texelW = v.texel.x * (v.texel.y > 0.5f ? c0.w : 1.0f);
    vec3 q = p + n * (texelW * (0.25f + 0.5f * sinT));
    vec4 c = shadowProject(v, q);
    // Outside the view (past the last cascade, behind a spot light): nothing it holds casts.
    if (!shadowInside(v, c)) return 1.0f;
    float texelUv = uMask.filtering.z;
    vec2 lo = v.rect.xy + 0.5f * texelUv, hi = v.rect.xy + v.rect.zw - 0.5f * texelUv;
    int filterMode = uMask.counts.y;
    if (filterMode == kFilterHard) return texture(uAtlas, vec3(clamp(c.xy, lo, hi), c.z));
    // The receiver plane's depth gradient over the atlas's uv.
    vec3 t1 = normalize(abs(n.y) < 0.9f ? cross(n, vec3(0, 1, 0)) : cross(n, vec3(1, 0, 0)));
    vec3 t2 = cross(n, t1);
    vec4 a = shadowProject(v, q + t1 * texelW), b = shadowProject(v, q + t2 * texelW);
    vec2 du = a.xy - c.xy, dv = b.xy - c.xy;
    float det = du.x * dv.y - du.y * dv.x;
    vec2 grad = vec2(0.0f);
    // Depth per texel along the light: the clamp's unit (tan 80° ≈ 5.7 of it per texel).
    float zPerTexel = abs(shadowProject(v, q + l * texelW).z - c.z);
    if (abs(det) > 1e-20f) {
        float dz1 = a.z - c.z, dz2 = b.z - c.z;
        grad = vec2(dz1 * dv.y - dz2 * du.y, dz2 * du.x - dz1 * dv.x) / det;
        float limit = 5.7f * zPerTexel / texelUv;
        float g = length(grad);
        if (g > limit) grad *= limit / g;
    }
    float radius = uMask.filtering.x; // texels
    if (filterMode == kFilterPcss) {
        // Blockers within the region that can shadow the receiver from the light's disc.
        float dr = linearDepth(v, c.z);
        float size = light.position.w; // m, or tan of the sun's angular radius
        bool sun = light.views.z == 2;
        // The region of the map that can hold a blocker of this receiver, from the nearest a
        // blocker can be (the view's near plane): its width at the receiver.
        float searchW = 2.0f * size * (dr - v.texel.z) / (sun ? 1.0f : v.texel.z);
        float search = clamp(0.5f * searchW / texelW, radius, 16.0f);
        float sum = 0.0f;
        int found = 0;
        for (int i = 0; i < 16; ++i) {
            vec2 d = vogel(i, 16, turn) * search * texelUv;
            vec2 uv = clamp(c.xy + d, lo, hi);
            float z = textureLod(uAtlasDepth, uv, 0.0f).r;
            if (z < c.z + dot(grad, uv - c.xy) - 2.0f * zPerTexel) {
                sum += linearDepth(v, z);
                ++found;
            }
        }
        if (found == 0) return 1.0f;
        float db = sum / float(found);
        // The penumbra's width at the receiver (similar triangles): the sun's 2 tan α (dr −
        // db), a disc's 2 R (dr − db) / db.
        float w = sun ? 2.0f * size * (dr - db) : 2.0f * size * (dr - db) / max(db, 1e-4f);
        radius = clamp(0.5f * w / texelW, radius, 16.0f);
    }
    // Early out, for kernels of up to 2 texels: the centre and four taps on the rim (each a
    // bilinear 2×2 compare) all lit or all shadowed: no edge under the kernel, the full filter
    // would agree. Most pixels are away from an edge; only a shadow under a texel and a half
    // wide between the taps could be missed. Wider kernels (PCSS, a large --pcf-radius) would
    // leave gaps that a pole's shadow fits in: they always take every tap.
    float probe = radius <= 2.0f ? 0.0f : 0.5f;
    for (int i = 0; i < 5 && radius <= 2.0f; ++i) {
        vec2 d = i == 0 ? vec2(0.0f)
                        : 0.85f * radius * texelUv *
                              vec2(i == 1 ? 1.0f : i == 2 ? -1.0f : 0.0f, i == 3 ? 1.0f : i == 4 ? -1.0f : 0.0f);
        vec2 uv = clamp(c.xy + d, lo, hi);
        probe += texture(uAtlas, vec3(uv, c.z + dot(grad, uv - c.xy)));
    }
    if (probe == 0.0f || probe == 5.0f) return probe / 5.0f;
    int taps = filterMode == kFilterPcss && radius > 3.0f ? 32 : 16;
    float lit = 0.0f;
    for (int i = 0; i < taps; ++i) {
        vec2 d = vogel(i, taps, turn) * radius * texelUv;
        vec2 uv = clamp(c.xy + d, lo, hi);
        lit += texture(uAtlas, vec3(uv, c.z + dot(grad, uv - c.xy)));
    }
    return lit / float(taps);
}

// A short ray march from the pixel towards the light in the depth buffer: occluded where the
// ray passes behind a visible surface by less than the thickness.
// Samples in the pixel the march starts from are skipped: that pixel's depth is its centre's,
// and on a surface seen at a grazing angle the ray's points within the same pixel lie behind
// it (every far floor would shadow itself).
float contactVisibility(vec3 pos, vec3 nView, vec3 lView, vec2 size, float jitter, ivec2 q,
                        float lightDistance) {
    // Never past the light: what lies behind a lamp does not shadow it.
    float reach = min(uMask.contact.x, 0.9f * lightDistance);
    int steps = int(uMask.contact.z);
    vec3 start = pos + nView * (0.002f * -pos.z);
    for (int i = 1; i <= steps; ++i) {
        vec3 r = start + lView * (reach * (float(i) - jitter) / float(steps));
        vec4 clip = uMask.projection * vec4(r, 1.0f);
        if (clip.w <= 0.0f) break;
        vec3 s = clip.xyz / clip.w * 0.5f + 0.5f;
        if (any(lessThan(s.xy, vec2(0.0f))) || any(greaterThan(s.xy, vec2(1.0f)))) break;
        ivec2 t = ivec2(s.xy * size);
        if (t == q) continue;
        float d = texelFetch(uDepth, t, 0).r;
        if (d >= 1.0f) continue;
        float scene = -viewPosition(s.xy, d).z;
        float behind = -r.z - scene;
        if (behind > 0.001f * scene && behind < uMask.contact.y) return 0.0f;
    }
    return 1.0f;
}

void main() {
    ivec2 size = textureSize(uDepth, 0);
    ivec2 q = ivec2(gl_GlobalInvocationID.xy);
    if (q.x >= size.x || q.y >= size.y) return;
    float depth = texelFetch(uDepth, q, 0).r;
    vec4 mask0 = vec4(1.0f), mask1 = vec4(1.0f);
    if (depth < 1.0f) {
        vec2 uv = (vec2(q) + 0.5f) / vec2(size);
        vec3 posV = viewPosition(uv, depth);
        vec3 nV = octDecode(texelFetch(uNormal, q, 0).rg);
        vec3 p = vec3(uMask.viewToWorld * vec4(posV, 1.0f));
        vec3 n = normalize(mat3(uMask.viewToWorld) * nV);
        // Noise of the output pixel (the G-buffer's less the guard band): the same pattern with
        // or without a guard band.
        vec2 pixel = vec2(q - ivec2(uMask.counts.z));
        float turn = 6.2831853f * interleavedGradientNoise(pixel);
        for (int k = 0; k < uMask.counts.x; ++k) {
            ShadowLightGpu L = lights[k];
            vec3 l = L.views.z == 2 ? -L.position.xyz : normalize(L.position.xyz - p);
            float vis = 0.0f; // facing away: its own surface shadows it
            // Outside a spot's cone or a light's range the light adds nothing: no lookup.
            bool reached = L.views.z == 2 ||
                           ((L.cascadeEnd.x <= 0.0f || distance(p, L.position.xyz) < L.cascadeEnd.x) &&
                            dot(-l, L.spot.xyz) > L.spot.w);
            if (dot(n, l) > 0.0f && reached) {
                int first = L.views.x;
                float z = -posV.z;
                int view = shadowViewOf(L, p, z);
                vis = viewVisibility(views[view], L, p, n, l, turn);
                if (L.views.z == 2 && L.views.y > 1) {
                    // Cascades: in the last blend band of a cascade's range, faded into the
                    // next one.
                    int c = view - first;
                    float end = L.cascadeEnd[c];
                    float begin = c == 0 ? 0.0f : L.cascadeEnd[c - 1];
                    float band = uMask.filtering.y * (end - begin);
                    if (c < L.views.y - 1 && band > 0.0f && z > end - band) {
                        float t = (z - (end - band)) / band;
                        vis = mix(vis, viewVisibility(views[first + c + 1], L, p, n, l, turn), t);
                    }
                }
                if (vis > 0.0f && uMask.contact.x > 0.0f) {
                    vec3 lV = normalize(transpose(mat3(uMask.viewToWorld)) * l);
                    vis = min(vis, contactVisibility(posV, nV, lV, vec2(size),
                                                     interleavedGradientNoise(pixel + 5.0f), q,
                                                     L.views.z == 2 ? 3.4e38f : distance(p, L.position.xyz)));
                }
            }
            // Written without dynamic indexing of a local array (slow in software drivers).
            bvec4 slot = equal(ivec4(k), ivec4(0, 1, 2, 3));
            if (k < 4)
                mask0 = mix(mask0, vec4(vis), slot);
            else
                mask1 = mix(mask1, vec4(vis), equal(ivec4(k), ivec4(4, 5, 6, 7)));
        }
    }
    imageStore(uMask0, q, mask0);
    if (uMask.counts.w > 0) imageStore(uMask1, q, mask1);
}
