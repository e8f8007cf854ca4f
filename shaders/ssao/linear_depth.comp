// Screen-space AO, step 1: the G-buffer's hardware depth to linear view depth (-z_view,
// > 0; the far plane where there is no geometry), level 0 of the depth MIP chain.
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D uDepth; // D32F, [0, 1]
layout(binding = 0, r32f) uniform writeonly image2D uLinear;
// From the projection (glm::perspective): linear = uDepthParams.x / (ndc + uDepthParams.y)
// with ndc = 2 d - 1, i.e. P[3][2] / (ndc + P[2][2]).
uniform vec2 uDepthParams;

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(uLinear);
    if (p.x >= size.x || p.y >= size.y) return;
    float ndc = texelFetch(uDepth, p, 0).r * 2.0f - 1.0f;
    imageStore(uLinear, p, vec4(uDepthParams.x / (ndc + uDepthParams.y), 0.0f, 0.0f, 0.0f));
}
