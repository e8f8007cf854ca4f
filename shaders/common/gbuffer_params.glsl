// The G-buffer pass's per-draw parameter block (shaders/passes/gbuffer/gbuffer.vert/.frag),
// shared with its C++ side (chiaro/render/passes/gbuffer/gbuffer_pass.h). The pass writes
// one block per draw into one uniform buffer per frame and binds each draw's range
// (GBufferDrawBlock { GBufferDraw uDraw; }, std140). Matrices are mat4 and colours vec4 so
// the C++ mirror aligned to 16 bytes has std140's offsets (a test asks the driver); the block
// is 256 bytes, a multiple of every GL_UNIFORM_BUFFER_OFFSET_ALIGNMENT seen in practice.
#ifndef CHIARO_GBUFFER_PARAMS_GLSL
#define CHIARO_GBUFFER_PARAMS_GLSL

struct GBufferDraw {
    mat4 modelView;         // object -> view space
    mat4 projection;        // view -> clip space
    mat4 normalToView;      // mat3 part: inverse-transpose of mat3(modelView)
    vec4 baseColor;         // rgb: linear albedo factor; a: KHR_materials_transmission's factor
    vec4 emissive;          // rgb: emitted luminance factor, cd/m²; a: IOR (< 0: a thick body)
    float metallic;         // factors of glTF's metallic-roughness model
    float roughness;
    float specular;         // KHR_materials_specular's factor (Phong: ks)
    float normalScale;      // glTF normalTexture.scale
    float occlusionStrength; // glTF occlusionTexture.strength
    int shadingModel;       // kShading* of common/lighting.glsl
    int textureMask;        // bit i: texture slot i is bound (base colour, MR, normal, emissive, occlusion)
    int vertexAoOffset;     // >= 0: the draw's first vertex in the per-vertex AO buffer; -1: none
};

#endif
