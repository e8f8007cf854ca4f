// Screen-space AO, step 1: level 0 of the depth MIP chain, the G-buffer's linear view
// depth (-z_view, > 0), with the far plane where there is no geometry. The G-buffer
// interpolates it from the vertices: the hyperbolic depth buffer would lose ~1e-4 of
// relative precision at a few metres (with a near plane of 0.01), enough for GTAO to see
// a flat floor's neighbours above its tangent plane.
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D uViewDepth; // R32F, 0 = empty
layout(binding = 0, r32f) uniform writeonly image2D uLinear;
uniform float uFar;

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(uLinear);
    if (p.x >= size.x || p.y >= size.y) return;
    float z = texelFetch(uViewDepth, p, 0).r;
    imageStore(uLinear, p, vec4(z > 0.0f ? z : uFar, 0.0f, 0.0f, 0.0f));
}
