#include "chiaro/env/sky.h"

#include "chiaro/core/color.h"
#include "chiaro/core/error.h"
#include "chiaro/core/parallel.h"
#include "chiaro/env/environment.h"
#include "chiaro/env/sh9.h"

#include <cmath>
#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace chiaro::env {

namespace {
constexpr double kPiD = 3.14159265358979323846;

struct Perez {
    float A, B, C, D, E;
    float operator()(float cosTheta, float gamma) const {
        const float c = std::max(cosTheta, 1e-3f); // at the horizon e^(B / cos) -> 0 (B < 0)
        const float cg = std::cos(gamma);
        return (1.0f + A * std::exp(B / c)) * (1.0f + C * std::exp(D * gamma) + E * cg * cg);
    }
};

// Preetham et al. 1999, appendix: the distribution coefficients of Y, x and y.
Perez perezY(float T) {
    return {0.1787f * T - 1.4630f, -0.3554f * T + 0.4275f, -0.0227f * T + 5.3251f,
            0.1206f * T - 2.5771f, -0.0670f * T + 0.3703f};
}
Perez perezX(float T) {
    return {-0.0193f * T - 0.2592f, -0.0665f * T + 0.0008f, -0.0004f * T + 0.2125f,
            -0.0641f * T - 0.8989f, -0.0033f * T + 0.0452f};
}
Perez perezYc(float T) {
    return {-0.0167f * T - 0.2608f, -0.0950f * T + 0.0092f, -0.0079f * T + 0.2102f,
            -0.0441f * T - 1.6537f, -0.0109f * T + 0.0529f};
}

// Zenith chromaticity: [T² T 1] M [θs³ θs² θs 1]ᵀ.
float zenithChromaticity(const float m[3][4], float T, float ts) {
    const float t[3] = {T * T, T, 1.0f};
    const float s[4] = {ts * ts * ts, ts * ts, ts, 1.0f};
    float r = 0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 4; ++j) r += t[i] * m[i][j] * s[j];
    return r;
}
constexpr float kZenithX[3][4] = {{0.00166f, -0.00375f, 0.00209f, 0.0f},
                                  {-0.02903f, 0.06377f, -0.03202f, 0.00394f},
                                  {0.11693f, -0.21196f, 0.06052f, 0.25886f}};
constexpr float kZenithY[3][4] = {{0.00275f, -0.00610f, 0.00317f, 0.0f},
                                  {-0.04214f, 0.08970f, -0.04153f, 0.00516f},
                                  {0.15346f, -0.26756f, 0.06670f, 0.26688f}};

glm::vec3 xyYToRec709(float x, float y, float Y) {
    if (y <= 0) return glm::vec3(0);
    const glm::vec3 xyz(x / y * Y, Y, (1.0f - x - y) / y * Y);
    return glm::max(xyzToRec709(xyz), glm::vec3(0));
}

glm::vec3 upperSky(const SkyParams& p, glm::vec3 d) {
    const float T = p.turbidity;
    const glm::vec3 s = p.sunDirection();
    const float thetaS = float(kPiD / 2) - glm::radians(p.sunElevationDegrees);
    const float gamma = std::acos(std::clamp(glm::dot(d, s), -1.0f, 1.0f));
    const float cosTheta = d.y;
    const Perez fY = perezY(T), fx = perezX(T), fy = perezYc(T);
    const float Yz = preethamZenithLuminance(T, thetaS);
    const float xz = zenithChromaticity(kZenithX, T, thetaS);
    const float yz = zenithChromaticity(kZenithY, T, thetaS);
    const float Y = Yz * fY(cosTheta, gamma) / fY(1.0f, thetaS);
    const float x = xz * fx(cosTheta, gamma) / fx(1.0f, thetaS);
    const float y = yz * fy(cosTheta, gamma) / fy(1.0f, thetaS);
    return xyYToRec709(x, y, Y);
}

/// The ground's luminance: albedo / pi times the sky's and the sun's illuminance on a
/// horizontal plane (the sky's by integrating its upper half at a coarse resolution).
glm::vec3 groundRadiance(const SkyParams& p) {
    const int W = 128, H = 64;
    glm::dvec3 E(0);
    for (int y = 0; y < H / 2; ++y) {
        const double dw = equirectTexelSolidAngle(y, W, H);
        for (int x = 0; x < W; ++x) {
            const glm::vec3 d = equirectTexelDirection(x, y, W, H);
            E += glm::dvec3(upperSky(p, d)) * (dw * d.y);
        }
    }
    const double sun = sunIlluminance(p) * std::sin(glm::radians(double(p.sunElevationDegrees)));
    return glm::vec3((E + glm::dvec3(sun)) * (double(p.groundAlbedo) / kPiD));
}

} // namespace

double sunSolidAngle() {
    const double r = 0.5 * double(kSunDiameterDegrees) * kPiD / 180.0;
    return 2.0 * kPiD * (1.0 - std::cos(r));
}

void SkyParams::validate() const {
    if (!(turbidity >= 1.7f && turbidity <= 10.0f))
        throw ParameterError("turbidity", "must be within 1.7..10 (Preetham's fitted range)");
    if (!(sunElevationDegrees >= 0.0f && sunElevationDegrees <= 90.0f))
        throw ParameterError("sun elevation", "must be within 0..90 degrees");
    if (!std::isfinite(sunAzimuthDegrees))
        throw ParameterError("sun azimuth", "must be a finite angle in degrees");
    if (!(groundAlbedo >= 0.0f && groundAlbedo <= 1.0f))
        throw ParameterError("albedo", "must be within 0..1");
}

glm::vec3 SkyParams::sunDirection() const {
    const float e = glm::radians(sunElevationDegrees), a = glm::radians(sunAzimuthDegrees);
    return {std::cos(e) * std::sin(a), std::sin(e), -std::cos(e) * std::cos(a)};
}

float preethamZenithLuminance(float T, float sunZenith) {
    const float chi = (4.0f / 9.0f - T / 120.0f) * (float(kPiD) - 2.0f * sunZenith);
    return 1000.0f * ((4.0453f * T - 4.9710f) * std::tan(chi) - 0.2155f * T + 2.4192f);
}

glm::vec3 skyRadiance(const SkyParams& p, glm::vec3 d) {
    d = glm::normalize(d);
    if (d.y >= 0) return upperSky(p, d);
    return groundRadiance(p);
}

namespace {

// Kasten & Young 1989's relative optical air mass at the sun's elevation (degrees).
double relativeAirMass(double elevationDegrees) {
    const double h = std::max(elevationDegrees, 0.0);
    return 1.0 / (std::sin(h * kPiD / 180.0) + 0.50572 * std::pow(h + 6.07995, -1.6364));
}

} // namespace

glm::vec3 sunColour(const SkyParams& p) {
    const double m = relativeAirMass(p.sunElevationDegrees);
    const double beta = 0.04608 * p.turbidity - 0.04586;
    const double lambda[3] = {0.65, 0.55, 0.45}; // µm
    glm::vec3 c;
    for (int i = 0; i < 3; ++i) {
        const double tau = 0.008735 * std::pow(lambda[i], -4.08) + beta * std::pow(lambda[i], -1.3);
        c[i] = float(std::exp(-m * tau));
    }
    return c / luminance(c);
}

float sunIlluminance(const SkyParams& p) {
    const double m = relativeAirMass(p.sunElevationDegrees);
    // Kasten 1996's Rayleigh optical thickness (m <= 20; past it the 1/(10.4 + 0.718 m) form).
    const double dR =
        m <= 20.0 ? 1.0 / (6.6296 + m * (1.7513 + m * (-0.1202 + m * (0.0065 - m * 0.00013))))
                  : 1.0 / (10.4 + 0.718 * m);
    return float(128000.0 * std::exp(-0.8662 * double(p.turbidity) * m * dR));
}

Light sunLight(const SkyParams& p) {
    Light l;
    l.type = Light::Type::Directional;
    l.direction = -p.sunDirection();
    l.intensity = sunIlluminance(p);
    l.colour = sunColour(p);
    return l;
}

Image skyEquirect(const SkyParams& p, int width, bool sunDisc) {
    p.validate();
    if (width < 8 || width % 2 != 0)
        throw ParameterError("sky size", "must be an even width of at least 8");
    const int W = width, H = width / 2;
    Image out(W, H, 3);
    const glm::vec3 ground = groundRadiance(p);
    parallelRows(H, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y)
            for (int x = 0; x < W; ++x) {
                const glm::vec3 d = equirectTexelDirection(x, y, W, H);
                out.setRgb(x, y, d.y >= 0 ? upperSky(p, d) : ground);
            }
    });
    if (!sunDisc) return out;
    const glm::vec3 s = p.sunDirection();
    const double cosR = std::cos(0.5 * double(kSunDiameterDegrees) * kPiD / 180.0);
    std::vector<std::pair<int, int>> disc;
    double area = 0;
    int bestX = 0, bestY = 0;
    float best = -2;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const glm::vec3 d = equirectTexelDirection(x, y, W, H);
            const float c = glm::dot(d, s);
            if (c > best) best = c, bestX = x, bestY = y;
            if (double(c) >= cosR) {
                disc.emplace_back(x, y);
                area += equirectTexelSolidAngle(y, W, H);
            }
        }
    if (disc.empty()) {
        disc.emplace_back(bestX, bestY);
        area = equirectTexelSolidAngle(bestY, W, H);
    }
    // The disc replaces the sky behind it; its texels carry the sun's whole illuminance
    // (the cosine over the disc is 1 to within 1e-5).
    const float L = float(double(sunIlluminance(p)) / area);
    for (const auto& [x, y] : disc) out.setRgb(x, y, glm::vec3(L));
    return out;
}

glm::vec3 turnAboutY(glm::vec3 d, float degrees) {
    const float a = glm::radians(degrees), c = std::cos(a), s = std::sin(a);
    return {c * d.x + s * d.z, d.y, -s * d.x + c * d.z};
}

SkyLighting skyLighting(const SkyParams& p, float rotationDegrees, int width) {
    SkyLighting out;
    out.environment.radiance = std::make_shared<Image>(skyEquirect(p, width, false));
    out.environment.rotationDegrees = rotationDegrees;
    out.sun = sunLight(p);
    out.sun.direction = turnAboutY(out.sun.direction, rotationDegrees);
    out.environment.sunDirection = turnAboutY(p.sunDirection(), rotationDegrees);
    out.environment.sunLuminance = float(double(out.sun.intensity) / sunSolidAngle());
    out.environment.sunRadiusDegrees = 0.5f * kSunDiameterDegrees;
    return out;
}

} // namespace chiaro::env
