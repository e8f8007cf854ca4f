#include "chiaro/volume/openvdb_io.h"

#include "chiaro/core/error.h"
#include "chiaro/core/input_file.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <fstream>
#include <openvdb/io/Stream.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/Dense.h>

namespace fs = std::filesystem;

namespace chiaro {

namespace {

// The same guard as the NRRD reader's: a dense copy past 2³² samples (16 GiB of float) is
// refused rather than allowed to take the machine's memory.
constexpr std::uint64_t kMaxVoxels = std::uint64_t(1) << 32;

/// OpenVDB's messages ("IoError: could not open …") on one line, without the class prefix.
std::string oneLine(std::string s) {
    for (const char* prefix : {"IoError: ", "ValueError: ", "TypeError: ", "LookupError: ",
                               "RuntimeError: ", "KeyError: ", "IndexError: "})
        if (s.rfind(prefix, 0) == 0) s.erase(0, std::strlen(prefix));
    std::replace(s.begin(), s.end(), '\n', ' ');
    return s;
}

bool isScalarReadable(const openvdb::GridBase& g) {
    return g.isType<openvdb::FloatGrid>() || g.isType<openvdb::DoubleGrid>() ||
           g.isType<openvdb::Int32Grid>();
}

/// Every grid of the file, read whole through a stream that throws on a short read.
/// OpenVDB's own io::File does not check its reads: a file cut inside its header sends it
/// round a loop of garbage length (34 s for a cut 96 kB file), and delayed loading would put
/// the failure off until a voxel is touched. OpenVDB's registry is set up once per process.
openvdb::GridPtrVecPtr readGrids(const fs::path& path) {
    checkInputFile(path);
    openvdb::initialize();
    if (!isVdbFile(path))
        throw IoError(path.string(), "is not an OpenVDB file (no VDB magic number)");
    std::ifstream in(path, std::ios::binary);
    in.exceptions(std::ios::failbit | std::ios::badbit);
    openvdb::io::Stream stream(in, /*delayLoad=*/false);
    return stream.getGrids();
}

template <typename F>
auto catchingVdb(const fs::path& path, F&& f) {
    try {
        return f();
    } catch (const Error&) {
        throw;
    } catch (const std::ios_base::failure&) {
        throw IoError(path.string(), "is cut short or corrupt (OpenVDB read past its end)");
    } catch (const openvdb::Exception& e) {
        throw IoError(path.string(), oneLine(e.what()));
    } catch (const std::exception& e) {
        // A stream cut short, a bad allocation from a corrupted count.
        throw IoError(path.string(),
                      fmt::format("cannot read the OpenVDB file ({})", oneLine(e.what())));
    }
}

glm::ivec3 ivec(const openvdb::Coord& c) {
    return {c.x(), c.y(), c.z()};
}

VdbGridInfo describe(const openvdb::GridBase& g) {
    VdbGridInfo info;
    info.name = g.getName();
    info.valueType = g.valueType();
    info.gridClass = openvdb::GridBase::gridClassToString(g.getGridClass());
    info.readable = isScalarReadable(g);
    // Metadata written with the grid (every OpenVDB since 2.0 writes it); a tree read in full
    // is measured instead.
    const auto bmin = g.getMetadata<openvdb::Vec3IMetadata>(openvdb::GridBase::META_FILE_BBOX_MIN);
    const auto bmax = g.getMetadata<openvdb::Vec3IMetadata>(openvdb::GridBase::META_FILE_BBOX_MAX);
    const auto count =
        g.getMetadata<openvdb::Int64Metadata>(openvdb::GridBase::META_FILE_VOXEL_COUNT);
    if (bmin && bmax) {
        info.activeMin = {bmin->value().x(), bmin->value().y(), bmin->value().z()};
        info.activeMax = {bmax->value().x(), bmax->value().y(), bmax->value().z()};
    } else if (g.baseTreePtr()) {
        const openvdb::CoordBBox box = g.evalActiveVoxelBoundingBox();
        if (!box.empty()) {
            info.activeMin = ivec(box.min());
            info.activeMax = ivec(box.max());
        }
    }
    if (count)
        info.activeVoxels = std::uint64_t(std::max<std::int64_t>(0, count->value()));
    else if (g.baseTreePtr())
        info.activeVoxels = g.activeVoxelCount();
    return info;
}

std::vector<VdbGridInfo> describeAll(const openvdb::GridPtrVec& grids) {
    std::vector<VdbGridInfo> out;
    for (const auto& g : grids) out.push_back(describe(*g));
    return out;
}

std::string gridList(const std::vector<VdbGridInfo>& grids) {
    std::vector<std::string> names;
    for (const auto& g : grids) names.push_back(fmt::format("'{}' ({})", g.name, g.valueType));
    return names.empty() ? "none" : fmt::format("{}", fmt::join(names, ", "));
}

template <typename GridT>
void copyDense(const GridT& grid, const openvdb::CoordBBox& box, float* out) {
    openvdb::tools::Dense<float, openvdb::tools::LayoutXYZ> dense(box, out);
    openvdb::tools::copyToDense(grid, dense, /*serial=*/false);
}

} // namespace

bool isVdbFile(const fs::path& path) {
    unsigned char magic[8] = {};
    FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return false;
    const std::size_t n = std::fread(magic, 1, sizeof magic, f);
    std::fclose(f);
    // OPENVDB_MAGIC, 0x56444220 ("VDB " read little-endian), written as a 64-bit integer.
    static constexpr unsigned char kMagic[8] = {0x20, 0x42, 0x44, 0x56, 0, 0, 0, 0};
    return n == 8 && std::memcmp(magic, kMagic, 8) == 0;
}

std::vector<VdbGridInfo> listVdbGrids(const fs::path& path) {
    return catchingVdb(path, [&] { return describeAll(*readGrids(path)); });
}

Volume readVdb(const fs::path& path, const std::string& grid, std::vector<VdbGridInfo>* gridsOut) {
    return catchingVdb(path, [&] {
        const openvdb::GridPtrVecPtr all = readGrids(path);
        const std::vector<VdbGridInfo> grids = describeAll(*all);
        if (gridsOut) *gridsOut = grids;
        std::string name = grid;
        if (name.empty()) {
            const auto density = std::find_if(grids.begin(), grids.end(), [](const auto& g) {
                return g.name == "density" && g.readable;
            });
            const auto scalar =
                std::find_if(grids.begin(), grids.end(), [](const auto& g) { return g.readable; });
            if (density != grids.end())
                name = density->name;
            else if (scalar != grids.end())
                name = scalar->name;
            else
                throw IoError(path.string(),
                              fmt::format("has no scalar grid (float, double or int32) to read; "
                                          "its grids: {}",
                                          gridList(grids)));
        }
        const openvdb::GridBase::Ptr g = openvdb::findGridByName(*all, name);
        if (!g)
            throw IoError(path.string(),
                          fmt::format("has no grid '{}'; its grids: {}", name, gridList(grids)));
        if (!isScalarReadable(*g))
            throw IoError(path.string(),
                          fmt::format("grid '{}' holds {} values; chiaro reads scalar grids "
                                      "(float, double, int32); its grids: {}",
                                      name, g->valueType(), gridList(grids)));
        const openvdb::math::Transform& xf = g->transform();
        if (!xf.isLinear())
            throw IoError(path.string(),
                          fmt::format("grid '{}' has a {} transform; chiaro reads linear "
                                      "(affine) ones",
                                      name, xf.mapType()));
        openvdb::CoordBBox box = g->evalActiveVoxelBoundingBox();
        if (box.empty())
            throw IoError(path.string(), fmt::format("grid '{}' has no active voxels", name));
        box.expand(1); // the inactive value around the data, so an isosurface closes
        const openvdb::Coord dim = box.dim();
        const std::uint64_t voxels =
            std::uint64_t(dim.x()) * std::uint64_t(dim.y()) * std::uint64_t(dim.z());
        if (voxels > kMaxVoxels)
            throw IoError(path.string(),
                          fmt::format("grid '{}' spans {} × {} × {} voxels, over the {} a dense "
                                      "volume may have",
                                      name, dim.x(), dim.y(), dim.z(), kMaxVoxels));

        Volume v;
        v.size = {dim.x(), dim.y(), dim.z()};
        v.values.resize(voxels);
        v.name = name;
        v.signedDistance = g->getGridClass() == openvdb::GRID_LEVEL_SET;
        v.storedType = g->isType<openvdb::DoubleGrid>()  ? VoxelType::Float64
                       : g->isType<openvdb::Int32Grid>() ? VoxelType::Int32
                                                         : VoxelType::Float32;
        if (const auto fg = openvdb::GridBase::grid<openvdb::FloatGrid>(g))
            copyDense(*fg, box, v.values.data());
        else if (const auto dg = openvdb::GridBase::grid<openvdb::DoubleGrid>(g))
            copyDense(*dg, box, v.values.data());
        else
            copyDense(*openvdb::GridBase::grid<openvdb::Int32Grid>(g), box, v.values.data());

        // Our index (0, 0, 0) is the box's minimum corner; each axis is one index step.
        const openvdb::Vec3d o = xf.indexToWorld(box.min().asVec3d());
        v.toWorld.origin = {o.x(), o.y(), o.z()};
        for (int a = 0; a < 3; ++a) {
            openvdb::Vec3d step = box.min().asVec3d();
            step[a] += 1.0;
            const openvdb::Vec3d d = xf.indexToWorld(step) - o;
            v.toWorld.axes[a] = glm::dvec3(d.x(), d.y(), d.z());
        }
        return v;
    });
}

} // namespace chiaro
