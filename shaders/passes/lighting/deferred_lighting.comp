// Deferred lighting in physical units with tiled light culling. One 16×16 work-group per
// screen tile: the tile's depth bounds and side planes cull the light list into shared
// memory, then each pixel shades with only its tile's lights. View space throughout; the
// position comes from depth through the inverse projection.
#include "common/lighting.glsl"
#include "common/ibl.glsl"
#include "common/sh9.glsl"
#include "common/lighting_params.glsl"
#include "common/fog.glsl"

layout(local_size_x = 16, local_size_y = 16) in;

layout(binding = 0) uniform sampler2D uDepth;
layout(binding = 1) uniform sampler2D uNormal;
layout(binding = 2) uniform sampler2D uBaseColor;
layout(binding = 3) uniform sampler2D uMaterial;
layout(binding = 4) uniform sampler2D uEmissive;
layout(binding = 5) uniform sampler2D uAo;
// The shadow mask (passes/shadow/shadow_mask.comp): a shadowed light's visibility in channel
// Light.spot.z of uShadowMask0 (0..3) or uShadowMask1 (4..7).
layout(binding = 6) uniform sampler2D uShadowMask0;
layout(binding = 10) uniform sampler2D uShadowMask1;
// The integrated froxel fog (passes/fog/fog_integrate.comp): layer k holds (the light
// scattered towards the eye, the transmittance) from the eye to slice boundary k + 1.
layout(binding = 11) uniform sampler3D uFog;
// The clouds (passes/clouds/): (scattered cd/m², transmittance) over the padded frame at
// reduced resolution, and the sun's transmittance through them over the scene's footprint.
layout(binding = 12) uniform sampler2D uClouds;
layout(binding = 13) uniform sampler2D uCloudShadow;
// Direct volume rendering (passes/volume/): (scattered cd/m², transmittance) per padded
// pixel, from the eye to this pixel's surface (or through the volume).
layout(binding = 14) uniform sampler2D uVolume;
layout(binding = 7) uniform sampler2D uBent; // GTAO bent normals, view space (uLighting.bentScale > 0)
layout(binding = 8) uniform samplerCube uEnvSpecular; // GGX-prefiltered environment (uLighting.environment)
layout(binding = 9) uniform sampler2D uDfg;           // split-sum (A, B) over (n.v, roughness)
// The HDR target (RenderOptions::hdrStorage): a float format or a packed encoding, maybe
// pre-exposed; hdrTargetStore writes it.
#ifndef CHIARO_HDR_FORMAT
#ifndef CHIARO_HDR_ENCODING
#define CHIARO_HDR_FORMAT rgba16f
#define CHIARO_HDR_LARGEST 65504.0f
#endif
#endif
#define CHIARO_HDR_TARGET_WRITER
#include "common/hdr_target.glsl"

struct Light {
    vec4 positionRange;   // view space; range (0 = unbounded)
    vec4 directionType;   // view space, from the light into the scene; type: 0 point, 1 spot, 2 directional
    vec4 colorIntensity;  // linear colour (luminance 1), intensity: cd (point/spot) or lux (directional)
    vec4 spot;            // cos inner, cos outer, shadow-mask channel (-1: none)
};
layout(std430, binding = 0) readonly buffer Lights { Light lights[]; };

layout(std140, binding = 0) uniform LightingBlock {
    LightingParams uLighting;
};

const int kMaxTileLights = 1024;
shared uint sMinZ;
shared uint sMaxZ;
shared int sCount;
shared int sLights[kMaxTileLights];

vec3 viewPosition(vec2 uv, float depth);

// The fog between the eye and view depth z along the pixel at uv: (scattered cd/m², T),
// linear between slice boundaries (the optical depth: exact in a homogeneous slice), nothing
// beyond the fog's far boundary. The optical depth comes per unit of ray length per unit
// depth (fog_integrate.comp) and is multiplied by this pixel's own ray length per depth; the
// scattered light, integrated along the froxel columns' rays, is scaled as 1 − T is between
// the nearest column's ray and this pixel's (both exact in homogeneous fog).
vec4 fogAt(vec2 uv, float z) {
    int n = uLighting.fogSlices;
    float u = fogSliceCoordinate(z, n, uLighting.fogNear, uLighting.fogFar);
    int k = min(int(floor(u)), n);
    // Linear in depth between the boundaries: the optical depth of a homogeneous slice is.
    float zk = fogSliceBoundary(k, n, uLighting.fogNear, uLighting.fogFar);
    float zk1 = fogSliceBoundary(min(k + 1, n), n, uLighting.fogNear, uLighting.fogFar);
    float f = k >= n ? 0.0f : clamp((z - zk) / max(zk1 - zk, 1e-6f), 0.0f, 1.0f);
    vec4 a = k == 0 ? vec4(0.0f) : textureLod(uFog, vec3(uv, (float(k) - 0.5f) / float(n)), 0.0f);
    vec4 b = k >= n ? a : textureLod(uFog, vec3(uv, (float(k) + 0.5f) / float(n)), 0.0f);
    vec2 cell = 0.5f / vec2(uLighting.fogGrid);
    vec3 column = viewPosition(clamp(uv, cell, 1.0f - cell), 1.0f), ray = viewPosition(uv, 1.0f);
    float tauPerDepth = mix(a.a, b.a, f);
    float T = exp(-tauPerDepth * length(ray) / -ray.z);
    float T0 = exp(-tauPerDepth * length(column) / -column.z);
    float grow = 1.0f - T0 > 1e-6f ? (1.0f - T) / (1.0f - T0) : 1.0f;
    return vec4(mix(a.rgb, b.rgb, f) * grow, T);
}

vec3 viewPosition(vec2 uv, float depth) {
    vec4 p = uLighting.invProjection * vec4(uv * 2.0f - 1.0f, depth * 2.0f - 1.0f, 1.0f);
    return p.xyz / p.w;
}

void main() {
    // p: the output pixel; q: the same pixel in the G-buffer, which may be larger by a guard
    // band (screen-space AO wants neighbours beyond the screen's edge).
    ivec2 size = textureSize(uDepth, 0);
    ivec2 outSize = imageSize(uHdrOut);
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 q = p + uLighting.guard;
    bool inside = p.x < outSize.x && p.y < outSize.y;
    uint lid = gl_LocalInvocationIndex;
    if (lid == 0u) {
        sMinZ = 0x7f7fffffu;
        sMaxZ = 0u;
        sCount = 0;
    }
    barrier();

    float depth = inside ? texelFetch(uDepth, q, 0).r : 1.0f;
    bool geometry = inside && depth < 1.0f;
    vec2 uv = (vec2(q) + 0.5f) / vec2(size);
    vec3 pos = viewPosition(uv, depth);
    if (geometry) { // distances along -z, as positive floats: their bits order like them
        atomicMin(sMinZ, floatBitsToUint(-pos.z));
        atomicMax(sMaxZ, floatBitsToUint(-pos.z));
    }
    barrier();

    if (uLighting.culling != 0) {
        // Tile frustum in view space: side planes through the eye and the tile's edges.
        vec2 tile0 = (vec2(gl_WorkGroupID.xy * 16u) + vec2(uLighting.guard)) / vec2(size);
        vec2 tile1 = (vec2((gl_WorkGroupID.xy + 1u) * 16u) + vec2(uLighting.guard)) / vec2(size);
        vec3 c00 = viewPosition(tile0, 1.0f);
        vec3 c10 = viewPosition(vec2(tile1.x, tile0.y), 1.0f);
        vec3 c01 = viewPosition(vec2(tile0.x, tile1.y), 1.0f);
        vec3 c11 = viewPosition(tile1, 1.0f);
        vec3 planes[4]; // normals point into the tile's frustum
        planes[0] = normalize(cross(c00, c01)); // left
        planes[1] = normalize(cross(c11, c10)); // right
        planes[2] = normalize(cross(c10, c00)); // bottom
        planes[3] = normalize(cross(c01, c11)); // top
        float zNear = uintBitsToFloat(sMinZ);
        float zFar = uintBitsToFloat(sMaxZ);
        bool empty = sMaxZ == 0u;
        for (int i = int(lid); i < uLighting.lightCount; i += 256) {
            Light L = lights[i];
            bool keep = true;
            float range = L.positionRange.w;
            if (L.directionType.w < 1.5f && range > 0.0f && !empty) {
                vec3 c = L.positionRange.xyz;
                keep = -c.z + range >= zNear && -c.z - range <= zFar;
                for (int k = 0; k < 4 && keep; ++k) keep = dot(planes[k], c) > -range;
            }
            if (empty) keep = false;
            if (keep) {
                int slot = atomicAdd(sCount, 1);
                if (slot < kMaxTileLights) sLights[slot] = i;
            }
        }
    }
    barrier();
    if (!inside) return;
    if (!geometry) {
        vec3 bg = uLighting.background.rgb;
        if (uLighting.backgroundMode == 1) {
            vec3 e = normalize(mat3(uLighting.viewToEnv) * viewPosition(uv, 1.0f));
            bg = textureLod(uEnvSpecular, e, uLighting.backgroundLevel).rgb;
            if (dot(e, uLighting.sunDisc.xyz) >= uLighting.sunDisc.w) bg = uLighting.sunLuminance.rgb;
        }
        if (uLighting.clouds != 0) { // in front of the sky, behind the fog
            vec4 c = textureLod(uClouds, uv, 0.0f);
            bg = bg * min(c.a, 1.0f) + c.rgb; // (a texel hidden by geometry holds T = 2)
        }
        if (uLighting.volume != 0) { // the volume in front of the sky
            vec4 vol = texelFetch(uVolume, q, 0);
            bg = bg * vol.a + vol.rgb;
        }
        if (uLighting.fog != 0) {
            vec4 fog = fogAt(uv, uLighting.fogFar);
            bg = bg * fog.a + fog.rgb;
        }
        hdrTargetStore(p, bg);
        return;
    }

    vec3 n = octDecode(texelFetch(uNormal, q, 0).rg);
    vec4 baseOcclusion = texelFetch(uBaseColor, q, 0);
    vec3 base = baseOcclusion.rgb;
    vec4 m = texelFetch(uMaterial, q, 0);
    vec3 v = normalize(-pos);
    // AO has the G-buffer's size, or is a 1×1 white texture: "no AO". It and the material's
    // occlusion multiply only the ambient term (C = C_ambient·AO + C_diffuse + C_specular).
    float ao = textureSize(uAo, 0).x == 1 ? 1.0f : texelFetch(uAo, q, 0).r;
    vec3 occlusion = uLighting.multiBounce != 0 ? gtaoMultiBounce(ao * baseOcclusion.a, base)
                                       : vec3(ao * baseOcclusion.a);
    vec3 nAmbient = n;
    if (uLighting.bentScale > 0) {
        vec3 b = texelFetch(uBent, q / uLighting.bentScale, 0).xyz;
        if (dot(b, b) > 0.25f) nAmbient = normalize(b);
    }
    vec3 ambient = hemisphereAmbient(uLighting.ambient.rgb, uLighting.ambientGround.rgb,
                                     dot(nAmbient, uLighting.upView.xyz));
    vec4 emissive = texelFetch(uEmissive, q, 0);
    vec3 color = emissive.rgb;
    int code = int(m.a * 255.0f + 0.5f);
    bool phong = code == kShadingPhong;
    // Codes 2..255: metallic-roughness with transmission (gbuffer.frag); emissive.a is the
    // IOR, negative for a thick body. Its F0 follows from the IOR (KHR_materials_ior) and
    // f90 fades with it, so that an index-matched surface (IOR 1) reflects nothing at all.
    float transmission = code >= 2 ? float(code - 1) / 254.0f : 0.0f;
    float ior = max(abs(emissive.a), 1.0f);
    float f0t = (ior - 1.0f) / (ior + 1.0f);
    f0t *= f0t;
    float specularFactor = transmission > 0.0f ? f0t / 0.04f : m.b;
    // The metallic-roughness model's specular lobe, shared by the ambient, the environment
    // and the lights: F0 and F90 (from the IOR for a transmissive surface), n.v, the mirror
    // direction and the lobe's dominant direction (the mirror bent towards n with the
    // roughness), and, where an ambient specular is drawn, its occlusion by the bent-normal
    // cones (GTAO) or by Lagarde's fit of the AO.
    float metallic = m.r, roughness = m.g;
    vec3 f0 = mix(vec3(0.04f * specularFactor), base, metallic);
    float f90 = mix(transmission > 0.0f ? min(1.0f, 25.0f * f0t) : specularFactor, 1.0f, metallic);
    float nv = max(dot(n, v), 1e-4f);
    vec3 mirror = 2.0f * dot(n, v) * n - v;
    vec3 dominant = normalize(mix(mirror, n, roughness * roughness));
    float so = 1.0f;
    if (!phong && (uLighting.ambientSpecular != 0 || uLighting.environment != 0)) {
        float visibility = ao * baseOcclusion.a;
        so = uLighting.bentScale > 0 ? specularOcclusionCones(nAmbient, mirror, visibility, roughness)
                                     : specularOcclusionLagarde(nv, visibility, roughness);
    }
    if (uLighting.ambientSpecular != 0 && !phong) {
        // Metallic-roughness: diffuse base (1 - metallic), and the specular lobe against
        // the ambient seen along the lobe's dominant direction.
        vec3 lobe = hemisphereAmbient(uLighting.ambient.rgb, uLighting.ambientGround.rgb,
                                      dot(dominant, uLighting.upView.xyz));
        color += base * (1.0f - metallic) * (1.0f - transmission) * ambient * occlusion +
                 envBrdfApprox(f0, f90, roughness, nv) * lobe * so;
    } else {
        color += base * (1.0f - transmission) * ambient * occlusion;
    }
    if (uLighting.environment != 0) {
        // Image-based lighting. Diffuse: the SH9 irradiance along the bent normal (GTAO) or
        // the normal, times the AO. Specular (metallic-roughness): the prefiltered cube
        // along the lobe's dominant direction times the split-sum DFG with multiple-
        // scattering compensation, occluded as the ambient specular is; the diffuse keeps
        // only the energy the specular layer leaves (1 - E_spec), so a white furnace stays
        // white at every roughness.
        mat3 toEnv = mat3(uLighting.viewToEnv);
        vec3 irradiance = sh9Irradiance(uLighting.sh, toEnv * nAmbient);
        if (phong) {
            color += base * irradiance / kPi * occlusion;
        } else {
            vec2 dfg = textureLod(uDfg, vec2(nv, roughness), 0.0f).rg;
            vec3 espec = environmentSpecular(f0, f90, dfg) * multiScatterCompensation(f0, dfg);
            float level = prefilterLevel(roughness, uLighting.envLevels);
            vec3 prefiltered = textureLod(uEnvSpecular, toEnv * dominant, level).rgb;
            vec3 body = base * (1.0f - metallic) * (vec3(1.0f) - espec);
            vec3 diffuse = body * irradiance / kPi * occlusion;
            if (transmission > 0.0f) {
                // Environment-only refraction (the HDRCubeMap sample): a thin wall passes
                // the view ray straight through; a thick body refracts it in and out as a
                // sphere does (Filament's approximation: the exit normal from the ray
                // inside). Total internal reflection keeps the inner ray.
                vec3 through = -v;
                if (emissive.a < 0.0f) {
                    vec3 r = refract(-v, n, 1.0f / ior);
                    vec3 n1 = normalize(dot(n, r) * r - 0.5f * n);
                    vec3 o = refract(r, n1, ior);
                    through = dot(o, o) > 0.0f ? o : r;
                }
                vec3 seen = textureLod(uEnvSpecular, toEnv * through, level).rgb;
                diffuse = mix(diffuse, body * seen, transmission);
            }
            color += diffuse + espec * prefiltered * so;
        }
    }
    int count = uLighting.culling != 0 ? min(sCount, kMaxTileLights) : uLighting.lightCount;
    for (int k = 0; k < count; ++k) {
        int index = uLighting.culling != 0 ? sLights[k] : k;
        Light L = lights[index];
        vec3 toLight;
        float E;
        if (L.directionType.w > 1.5f) { // directional: illuminance in lux
            toLight = -L.directionType.xyz;
            E = L.colorIntensity.w * max(dot(n, toLight), 0.0f);
        } else {
            toLight = L.positionRange.xyz - pos;
            E = pointIlluminance(L.colorIntensity.w, toLight, n, L.positionRange.w);
            if (L.directionType.w > 0.5f)
                E *= spotFactor(toLight, L.directionType.xyz, L.spot.x, L.spot.y);
            toLight = normalize(toLight);
        }
        if (index == uLighting.cloudSun) // the sun through the clouds
            E *= textureLod(uCloudShadow, (uLighting.cloudShadowFromView * vec4(pos, 1.0f)).xy, 0.0f).r;
        if (E <= 0.0f) continue;
        int channel = int(L.spot.z);
        if (channel >= 0)
            E *= channel < 4 ? texelFetch(uShadowMask0, q, 0)[channel]
                             : texelFetch(uShadowMask1, q, 0)[channel - 4];
        // Shading model from the material (gbuffer.frag): kShading* of common/lighting.glsl.
        vec3 shaded;
        if (phong) {
            shaded = shadePhong(base, m.b, m.g, n, v, toLight, E);
        } else if (transmission > 0.0f) {
            // Glass under a light: the lobe's F0 and F90 (from the IOR), the diffuse share
            // what the transmission leaves.
            vec3 spec = dot(n, toLight) > 0.0f ? ggxSpecular(n, v, toLight, roughness, f0, f90)
                                               : vec3(0.0f);
            shaded = (base * ((1.0f - transmission) * (1.0f - metallic) / kPi) + spec) * E;
        } else {
            shaded = shadeLight(base, m.r, m.g, m.b, n, v, toLight, E);
        }
        color += L.colorIntensity.rgb * shaded;
    }
    if (uLighting.volume != 0) { // the volume between the eye and the surface
        vec4 vol = texelFetch(uVolume, q, 0);
        color = color * vol.a + vol.rgb;
    }
    if (uLighting.fog != 0) { // in cd/m², before exposure: what the surface sends, dimmed, plus
                              // what the fog scatters towards the eye on the way
        vec4 fog = fogAt(uv, -pos.z);
        color = color * fog.a + fog.rgb;
    }
    // Clamped to the target's largest finite value (an HDRI's sun in a mirror would be
    // infinite in half floats), or encoded.
    hdrTargetStore(p, color);
}
