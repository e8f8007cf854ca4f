#pragma once
// OpenVDB grids (Museth 2013; Debian's libopenvdb-dev): sparse volumes of simulations (smoke
// and fire densities, temperatures) and level sets (narrow-band signed distances). chiaro's
// volume tools work on dense grids, so a grid is made dense over its active voxels' box, grown
// by one voxel each side so that an isosurface of data touching the box still closes; voxels
// outside the active set take the tree's inactive values (the background, and a level set's
// negative interior, −background, from its tiles).
//
// Read: scalar grids of float, double and int32 (half-float files read as float). Vector grids
// (velocities) are refused with their names. World space is the grid's transform: a linear map
// (scale, rotation, translation; OpenVDB's index coordinates are voxel centres, as chiaro's);
// a frustum map is refused. Units are the file's (OpenVDB stores none; Houdini's are metres).
//
// NanoVDB files (.nvdb) are not read: Debian's OpenVDB is built without NanoVDB's headers.
#include "chiaro/volume/volume.h"

#include <filesystem>
#include <string>
#include <vector>

namespace chiaro {

/// One grid of a .vdb file.
struct VdbGridInfo {
    std::string name;
    std::string valueType;                  ///< "float", "double", "int32", "vec3s", …
    std::string gridClass;                  ///< "level set", "fog volume", "staggered" or "unknown"
    glm::ivec3 activeMin{0}, activeMax{-1}; ///< the active voxels' box, inclusive (index space)
    std::uint64_t activeVoxels = 0;
    bool readable = false; ///< a scalar grid readVdb makes dense
};

/// Whether `path` starts with OpenVDB's magic number.
bool isVdbFile(const std::filesystem::path& path);

/// The grids of `path`, in file order (the whole file is read). Throws IoError when it is not a
/// readable .vdb file.
std::vector<VdbGridInfo> listVdbGrids(const std::filesystem::path& path);

/// Reads grid `grid` of `path` (empty: the one named "density" if there is one, else the first
/// scalar grid) as a dense volume; Volume::name is the grid's name. Throws IoError naming the
/// file and the problem: not a VDB file, no such grid (the message lists the file's grids), a
/// vector grid, an empty grid, a non-linear transform, an active box over 2³² voxels.
/// `grids`, when given, receives listVdbGrids' answer from the same read.
Volume readVdb(const std::filesystem::path& path, const std::string& grid = {},
               std::vector<VdbGridInfo>* grids = nullptr);

} // namespace chiaro
