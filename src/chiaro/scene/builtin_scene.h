#pragma once
// The built-in scene, made to exercise HDR: a dim room lit by a few lamps, with window
// openings onto a sunlit (100 000 lux) yard under a bright sky. Units: metres.
#include "chiaro/scene/scene.h"

namespace chiaro {

/// Lights: the sun (directional, 100 000 lux, light 0, shadowed) and three 150 cd lamps
/// under the ceiling. Sky: 8 000 cd/m². A camera path from the back of the room out
/// through the right-hand window into the yard.
RenderScene builtinScene();

} // namespace chiaro
