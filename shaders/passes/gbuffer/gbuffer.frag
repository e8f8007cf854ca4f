// G-buffer layout (render targets of chiaro::render::GBuffer):
//   0 RG16_SNORM  octahedral view-space normal (two-sided: turned towards the camera)
//   1 RGBA16F     base colour (linear), alpha = occlusion of the ambient: the material's
//                 occlusion texture × the object-space AO of the vertices (1 without)
//   2 RGBA8       metallic, roughness, specular, shading model / 255
//   3 RGBA16F     emissive luminance, cd/m^2 (+ the per-vertex indirect light reflected)
//   4 R32F        linear view depth -z_view (0 = no geometry)
//   depth D32F
#include "common/gbuffer_params.glsl"
#include "common/lighting.glsl"

layout(std140, binding = 0) uniform GBufferDrawBlock { GBufferDraw uDraw; };

in vec3 vNormal;
in vec3 vViewPosition;
in vec2 vUv;
in float vVertexAo;
in vec3 vIndirect;

layout(binding = 0) uniform sampler2D uBaseColorTex;         // sRGB texture: reads linear
layout(binding = 1) uniform sampler2D uMetallicRoughnessTex; // G roughness, B metallic
layout(binding = 2) uniform sampler2D uNormalTex;            // tangent space
layout(binding = 3) uniform sampler2D uEmissiveTex;          // sRGB
layout(binding = 4) uniform sampler2D uOcclusionTex;         // R

// Tangent frame from screen-space derivatives (Schüler 2013, "Followup: Normal Mapping
// Without Precomputed Tangents"): no tangent attribute is needed.
mat3 cotangentFrame(vec3 n, vec3 p, vec2 uv) {
    vec3 dp1 = dFdx(p);
    vec3 dp2 = dFdy(p);
    vec2 duv1 = dFdx(uv);
    vec2 duv2 = dFdy(uv);
    vec3 dp2perp = cross(dp2, n);
    vec3 dp1perp = cross(n, dp1);
    vec3 t = dp2perp * duv1.x + dp1perp * duv2.x;
    vec3 b = dp2perp * duv1.y + dp1perp * duv2.y;
    float invmax = inversesqrt(max(max(dot(t, t), dot(b, b)), 1e-20f));
    return mat3(t * invmax, b * invmax, n);
}


layout(location = 0) out vec2 oNormal;
layout(location = 1) out vec4 oBaseColor;
layout(location = 2) out vec4 oMaterial;
layout(location = 3) out vec4 oEmissive;
layout(location = 4) out float oViewDepth;

void main() {
    vec3 n = normalize(vNormal);
    if (!gl_FrontFacing) n = -n;
    if ((uDraw.textureMask & 4) != 0) {
        vec3 t = texture(uNormalTex, vUv).xyz * 2.0f - 1.0f;
        t.xy *= uDraw.normalScale;
        // glTF's tangent space has +Y along increasing image rows upwards, i.e. along -t.
        t.y = -t.y;
        n = normalize(cotangentFrame(n, vViewPosition, vUv) * t);
    }
    vec3 base = uDraw.baseColor.rgb;
    if ((uDraw.textureMask & 1) != 0) base *= texture(uBaseColorTex, vUv).rgb;
    float metallic = uDraw.metallic;
    float roughness = uDraw.roughness;
    if ((uDraw.textureMask & 2) != 0) {
        vec4 mr = texture(uMetallicRoughnessTex, vUv);
        roughness *= mr.g;
        metallic *= mr.b;
    }
    vec3 emissive = uDraw.emissive.rgb;
    if ((uDraw.textureMask & 8) != 0) emissive *= texture(uEmissiveTex, vUv).rgb;
    float occlusion = 1.0f;
    if ((uDraw.textureMask & 16) != 0) occlusion = 1.0f + uDraw.occlusionStrength * (texture(uOcclusionTex, vUv).r - 1.0f);
    occlusion *= vVertexAo;
    // The per-vertex indirect irradiance (disks) reflected by the pixel's diffuse albedo:
    // emitted light to the lighting pass, L = ρ E / π (cd/m²).
    float transmitted = uDraw.shadingModel == kShadingMetallicRoughness ? uDraw.baseColor.a : 0.0f;
    emissive += base * (1.0f - metallic) * (1.0f - clamp(transmitted, 0.0f, 1.0f)) * vIndirect *
                0.318309886f;
    oNormal = octEncode(n);
    oBaseColor = vec4(base, occlusion);
    // The shading model's byte: 0 metallic-roughness, 1 Phong, and 2..255 metallic-roughness
    // with transmission t = (code - 1) / 254; the emissive target's alpha then holds the IOR.
    int code = uDraw.shadingModel;
    float transmission = uDraw.baseColor.a;
    if (code == kShadingMetallicRoughness && transmission > 0.0f)
        code = 1 + int(ceil(clamp(transmission, 0.0f, 1.0f) * 254.0f));
    oMaterial = vec4(metallic, roughness, uDraw.specular, float(code) / 255.0f);
    oEmissive = vec4(emissive, code >= 2 ? uDraw.emissive.a : 1.0f);
    oViewDepth = -vViewPosition.z;
}
