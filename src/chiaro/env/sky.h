#pragma once
// An analytic daylight sky in cd/m²: Preetham, Shirley & Smits 1999, "A Practical Analytic
// Model for Daylight" — the Perez et al. 1993 distribution F(theta, gamma) = (1 + A e^(B /
// cos theta)) (1 + C e^(D gamma) + E cos² gamma) for the luminance Y and the chromaticities
// x, y, with coefficients linear in the turbidity T, scaled to the zenith values
//   Yz = (4.0453 T - 4.9710) tan chi - 0.2155 T + 2.4192 kcd/m², chi = (4/9 - T/120)(pi - 2
//   theta_s)
// and the paper's cubic zenith chromaticities. Below the horizon: a Lambertian ground of
// albedo `groundAlbedo` under this sky and the sun.
//
// The sun: a disc 0.53° across whose illuminance at the ground (on a plane facing it) is
// sunIlluminance(): 128 klx outside the atmosphere, attenuated along the relative air mass
// (Kasten & Young 1989) with the ESRA clear-sky beam model (Rigollier et al. 2000: Linke
// turbidity T, Kasten's Rayleigh optical thickness). The renderer's directional light is
// this sun (sunLight()), so the disc in the sky and the light on the ground are one source.
#include "chiaro/core/image.h"
#include "chiaro/scene/light.h"
#include "chiaro/scene/scene.h"

#include <glm/vec3.hpp>

namespace chiaro::env {

/// The sun's angular diameter, degrees, and the solid angle of its disc, sr.
inline constexpr float kSunDiameterDegrees = 0.53f;
double sunSolidAngle();

struct SkyParams {
    float turbidity = 2.5f;         ///< 1.7 (very clear) .. 10 (hazy); the model's range
    float sunElevationDegrees = 35; ///< above the horizon, 0..90
    float sunAzimuthDegrees = 0;    ///< 0: towards -Z (the equirect's centre), 90: +X
    float groundAlbedo = 0.2f;      ///< the ground below the horizon, 0..1
    /// Throws ParameterError outside the ranges above.
    void validate() const;
    /// Unit vector towards the sun (world space, +Y up).
    glm::vec3 sunDirection() const;
};

/// Zenith luminance Yz, cd/m², for turbidity T and the sun's zenith angle (radians).
float preethamZenithLuminance(float turbidity, float sunZenith);
/// The sky's radiance towards unit direction d above the horizon, linear Rec.709 RGB in cd/m²
/// (the sun's disc not included); below the horizon the ground.
glm::vec3 skyRadiance(const SkyParams& params, glm::vec3 d);
/// The sun's illuminance, lux, on a plane facing it at the ground.
float sunIlluminance(const SkyParams& params);
/// The sun's colour at the ground, linear Rec.709 of luminance 1: the extraterrestrial sun
/// (taken as white) through the air mass of the path, per channel at 650, 550 and 450 nm:
/// Rayleigh's optical thickness 0.008735 λ^-4.08 and the aerosols' Ångström law β λ^-1.3
/// with β = 0.04608 T − 0.04586 (Preetham et al. 1999, appendix), so a low sun is orange and
/// clouds and surfaces it lights turn with the sky.
glm::vec3 sunColour(const SkyParams& params);
/// The directional light of that sun: shining along -sunDirection(), sunIlluminance() lux,
/// sunColour() (the disc in the sky is drawn white: it is far past any display's white).
Light sunLight(const SkyParams& params);

/// The sky as a width x width/2 equirect in cd/m² (top row the zenith). With `sunDisc`, the
/// texels whose centres lie inside the disc (at least the nearest one) get a radiance scaled
/// so that their solid angles times it give exactly sunIlluminance(): the map's own
/// integral and the directional light agree whatever the resolution.
Image skyEquirect(const SkyParams& params, int width, bool sunDisc);

/// The sky as the renderer takes it: the map without its disc (SH9 and the prefiltered cube
/// light the scene) with the disc drawn behind the scene, and the sun as the shadowed
/// directional light; one source of truth for both. `rotationDegrees` turns the sky about
/// +Y (right-handed, as --environment-rotation), and its sun with it.
struct SkyLighting {
    EnvironmentLight environment;
    Light sun;
};
SkyLighting skyLighting(const SkyParams& params, float rotationDegrees = 0, int width = 512);

/// d turned about +Y by `degrees` (right-handed: +90 takes -Z to -X), as an environment's
/// rotation turns it.
glm::vec3 turnAboutY(glm::vec3 d, float degrees);

} // namespace chiaro::env
