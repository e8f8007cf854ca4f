// Flying Edges' passes compiled for the POPCNT instruction (x86-64-v2: every x86 CPU since
// 2008); extractIsosurface calls them where the CPU has it (flying_edges_passes.h).
#if defined(__x86_64__) || defined(__i386__)
#pragma GCC target("popcnt")
#endif
#define CHIARO_FLYING_EDGES_NAMESPACE flying_edges_popcnt
#include "chiaro/volume/flying_edges_passes.h"

namespace chiaro {

Mesh flyingEdgesPopcnt(const Volume& volume, const IsosurfaceParams& params,
                       IsosurfaceStats& stats) {
    return flying_edges_popcnt::flyingEdges(volume, params, stats);
}

} // namespace chiaro
