// Temporal accumulation for sequences: each pixel is reprojected into the previous frame;
// where the previous frame saw the same surface (its linear depth within 2% of where this
// point was) the new estimate joins an exponential history, weight 1/(n + 1) up to
// uMaxFrames; elsewhere (disocclusion, outside the previous view) the history restarts.
// The noise pattern changes every frame, so the history averages different patterns.
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D uCurrent;      // this frame's AO
layout(binding = 1) uniform sampler2D uDepth;        // this frame's linear depth
layout(binding = 2) uniform sampler2D uHistory;      // RG: AO, frame count
layout(binding = 3) uniform sampler2D uHistoryDepth; // previous linear depth
layout(binding = 0, rg16f) uniform writeonly image2D uOutHistory;
layout(binding = 1, r16f) uniform writeonly image2D uOut;
uniform vec2 uNdcToView;
uniform mat4 uCurrentToPrevious; // view space now -> view space of the previous frame
uniform float uBackgroundDepth;
uniform int uMaxFrames;
uniform int uReset;

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(uOut);
    if (p.x >= size.x || p.y >= size.y) return;
    float ao = texelFetch(uCurrent, p, 0).r;
    float z = texelFetch(uDepth, p, 0).r;
    float frames = 1.0f;
    if (uReset == 0 && z < uBackgroundDepth) {
        vec2 ndc = (vec2(p) + 0.5f) / vec2(size) * 2.0f - 1.0f;
        vec3 P = vec3(ndc * uNdcToView * z, -z);
        vec3 Q = (uCurrentToPrevious * vec4(P, 1.0f)).xyz;
        float zq = -Q.z;
        if (zq > 1e-6f) {
            vec2 prevNdc = Q.xy / (zq * uNdcToView);
            ivec2 t = ivec2(floor((prevNdc * 0.5f + 0.5f) * vec2(size)));
            if (all(greaterThanEqual(t, ivec2(0))) && all(lessThan(t, size))) {
                float zh = texelFetch(uHistoryDepth, t, 0).r;
                if (abs(zh - zq) < 0.02f * zq) {
                    vec2 h = texelFetch(uHistory, t, 0).rg;
                    frames = min(h.y + 1.0f, float(uMaxFrames));
                    ao = mix(h.x, ao, 1.0f / frames);
                }
            }
        }
    }
    imageStore(uOutHistory, p, vec4(ao, frames, 0.0f, 0.0f));
    imageStore(uOut, p, vec4(ao, 0.0f, 0.0f, 0.0f));
}
