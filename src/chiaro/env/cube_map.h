#pragma once
// Cube maps on the CPU: six square faces in GL's order and orientation (common/ibl.glsl's
// cubeDirection), RGB cd/m². The reference the GPU passes are tested against, and what
// `chiaro env` writes.
#include "chiaro/core/image.h"

#include <array>
#include <glm/vec3.hpp>

namespace chiaro::env {

class CubeMap {
  public:
    CubeMap() = default;
    explicit CubeMap(int size);
    int size() const { return m_size; }
    Image& face(int f) { return m_faces[std::size_t(f)]; }
    const Image& face(int f) const { return m_faces[std::size_t(f)]; }
    /// Bilinear on the face that direction d (any length) falls on; taps past its edge read
    /// the neighbouring face (seamless, as GL with GL_TEXTURE_CUBE_MAP_SEAMLESS; at the
    /// corners, where three faces meet, the two filters differ slightly).
    glm::vec3 sample(glm::vec3 d) const;
    /// The direction through the centre of texel (x, y) of face f, unit length.
    glm::vec3 texelDirection(int f, int x, int y) const;
    /// The exact solid angle of texel (x, y) (any face: they are all alike).
    double texelSolidAngle(int x, int y) const;
    /// The next MIP level: 2x2 texels averaged with their solid angles as weights.
    CubeMap downsampled() const;

  private:
    int m_size = 0;
    std::array<Image, 6> m_faces;
};

/// The six faces laid out as a horizontal cross (4:3): the up face above, four around the
/// horizon, the down face below (HDRShop's and the DirectX samples' layout), each cell as
/// seen from inside the cube: moving right in a cell turns right in this right-handed
/// world. (GL's faces are left-handed, so the cells are GL's mirrored in x: +Z's cell has
/// -X to its right.)
Image cubeToCross(const CubeMap& cube);
/// The inverse, from a horizontal cross (4:3) or a vertical one (3:4, -Z below -Y, turned
/// upside down). The size must be a multiple of the cells.
CubeMap crossToCube(const Image& cross, bool vertical);

/// Each face texel the average of a 2x2 grid of bilinear equirect samples.
CubeMap equirectToCube(const Image& equirect, int size);
/// Each equirect texel the average of a 2x2 grid of bilinear cube samples.
Image cubeToEquirect(const CubeMap& cube, int width, int height);

} // namespace chiaro::env
