#pragma once
// A scalar volume as chiaro's volume tools see it: a regular grid of float samples (x
// fastest, then y, then z), the type the file stored them in, and the affine map from a
// sample's index to world space (millimetres for medical data, whatever the file says
// otherwise). Every reader (NRRD, raw + JSON sidecar, DICOM, OpenVDB) returns one; the isosurface
// extractor and the volume renderer take one.
//
// Samples are converted to float32 on reading: 4 bytes a voxel (512 MiB for 512³), exact
// for every 8- and 16-bit type, and the precision the GPU's 3-D textures filter in.
#include "chiaro/core/large_buffer.h"
#include "chiaro/scene/mesh.h"

#include <cstddef>
#include <cstdint>
#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace chiaro {

/// The sample types NRRD names (int8 … float64).
enum class VoxelType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float32, Float64 };

/// Bytes per sample of `t`.
std::size_t voxelBytes(VoxelType t);
/// NRRD's canonical name: "int8", "uint8", … "float", "double".
std::string_view voxelTypeName(VoxelType t);

/// Voxel index (i, j, k), the sample's centre, to world: world = origin + axes · (i, j, k).
/// The columns of `axes` are NRRD's `space directions`: one step along each index axis.
struct VoxelToWorld {
    glm::dmat3 axes{1.0};
    glm::dvec3 origin{0.0};

    glm::dvec3 apply(const glm::dvec3& index) const { return origin + axes * index; }
    /// The length of each axis' step (NRRD's spacings), in world units.
    glm::dvec3 spacing() const;
};

struct Volume {
    glm::ivec3 size{0}; ///< samples along x, y, z
    /// size.x · size.y · size.z samples, x fastest. Huge pages, and resize() does not zero
    /// (core/large_buffer.h): a 512³ volume's first touch costs 50 ms, not a second.
    std::vector<float, LargeAllocator<float>> values;
    VoxelType storedType = VoxelType::Float32; ///< the type in the file
    VoxelToWorld toWorld;
    std::string space; ///< NRRD's `space` ("left-posterior-superior", …); may be empty
    std::string units; ///< world units ("mm"); empty when the file does not say
    std::string name;  ///< the grid's name in an OpenVDB file ("density"); empty otherwise
    /// The samples are signed distances, negative inside (an OpenVDB level set): an
    /// isosurface's inside is below its value.
    bool signedDistance = false;

    std::size_t voxelCount() const { return std::size_t(size.x) * size.y * size.z; }
    std::size_t index(int i, int j, int k) const {
        return (std::size_t(k) * size.y + j) * size.x + i;
    }
    float at(int i, int j, int k) const { return values[index(i, j, k)]; }
};

/// The box of `v`'s sample centres in world space, each coordinate times `scale` (the
/// corners of index space [0, size − 1] through the voxel-to-world map).
Bounds volumeBounds(const Volume& v, double scale = 1.0);

/// The value range and the percentiles of a volume's samples, for `volume info` and the
/// renderer's default window.
struct VolumeStats {
    float min = 0, max = 0;
    double mean = 0;
    std::size_t nonFinite = 0; ///< NaN and infinite samples, left out of everything else
    /// Percentiles 1, 5, 25, 50, 75, 95, 99: the samples of rank round(p/100 · (n − 1)),
    /// exact (a 65536-bin histogram finds each one's bin, a second pass its samples).
    struct Percentile {
        double p;
        float value;
    };
    std::vector<Percentile> percentiles;
};

/// One pass over the samples (parallel, deterministic).
VolumeStats volumeStats(const Volume& v);

} // namespace chiaro
