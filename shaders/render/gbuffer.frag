// G-buffer layout (render targets of chiaro::render::GBuffer):
//   0 RG16_SNORM  octahedral view-space normal (two-sided: turned towards the camera)
//   1 RGBA16F     base colour (linear), alpha unused
//   2 RGBA8       metallic, roughness, specular, shading model / 255
//   3 RGBA16F     emissive luminance, cd/m^2
//   depth D32F
#include "common/lighting.glsl"

in vec3 vNormal;
in vec2 vUv;

uniform vec3 uBaseColor;
uniform float uMetallic;
uniform float uRoughness;
uniform float uSpecular;
uniform int uShadingModel; // 0 metallic-roughness PBR, 1 Phong
uniform vec3 uEmissive;    // cd/m^2

layout(location = 0) out vec2 oNormal;
layout(location = 1) out vec4 oBaseColor;
layout(location = 2) out vec4 oMaterial;
layout(location = 3) out vec4 oEmissive;

void main() {
    vec3 n = normalize(vNormal);
    if (!gl_FrontFacing) n = -n;
    oNormal = octEncode(n);
    oBaseColor = vec4(uBaseColor, 1.0f);
    oMaterial = vec4(uMetallic, uRoughness, uSpecular, float(uShadingModel) / 255.0f);
    oEmissive = vec4(uEmissive, 1.0f);
}
