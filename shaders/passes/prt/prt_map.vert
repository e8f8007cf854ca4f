// PRT shading per texel: the mesh's positions and UVs; the transfer is read per pixel from
// the maps (prt_map.frag).
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec2 aUv;

layout(location = 0) uniform mat4 uViewProjection;

out vec2 vUv;

void main() {
    // The maps' row 0 is v = 1 (rasteriseUvAtlas) and was uploaded first: sampled at 1 - v.
    vUv = vec2(aUv.x, 1.0f - aUv.y);
    gl_Position = uViewProjection * vec4(aPosition, 1.0f);
}
