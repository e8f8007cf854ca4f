#pragma once
// The built-in scene, made to exercise HDR: a dim room lit by a few lamps, with window
// openings onto a sunlit (100 000 lux) yard under a bright sky. Units: metres.
#include "chiaro/scene/scene.h"

namespace chiaro {

/// Lights: the sun (directional, 100 000 lux, light 0, shadowed) and three 150 cd lamps
/// under the ceiling. Sky: 8 000 cd/m². A camera path from the back of the room out
/// through the right-hand window into the yard.
RenderScene builtinScene();

/// `builtin:spheres`, image-based lighting's test card (as the glTF sample viewer's and
/// Filament's material grids): two rows of five spheres of radius 0.4 m on a grey floor,
/// white-ish metal (top) and a red dielectric (bottom) at roughness 0, 0.25, 0.5, 0.75, 1
/// left to right. No lights: an environment or the sky lights it.
RenderScene builtinSpheres();

/// `builtin:cubemap`, the DirectX 9 HDRCubeMap sample's scene: a mirror sphere and a glass
/// torus-knot stand-in (a thick glass torus, IOR 1.5) and a thin glass sphere floating in
/// an HDR environment, which they reflect and refract. No lights, no floor: give it an
/// environment (or it gets the default sky).
RenderScene builtinCubemap();

/// `builtin:cornell`, a Cornell box for indirect light (`render --indirect disks`): a 2 m
/// box open at the front (+z), white floor, ceiling and back wall, a red left and a green
/// right wall (the classic albedos 0.73, (0.63, 0.065, 0.05), (0.14, 0.45, 0.09)), a white
/// block on the floor, lit only by a 100 cd point light under the ceiling (its shadows, no
/// ambient: whatever lights the ceiling is indirect). Each wall is 16×16 quads, so the
/// per-vertex light has vertices to live on.
RenderScene builtinCornell();

} // namespace chiaro
