#pragma once
// Volume files: NRRD (teem's format, http://teem.sourceforge.net/nrrd/format.html) with the
// data attached (.nrrd) or detached (.nhdr + data file), and raw samples described by a
// small JSON sidecar. Every malformed field, a missing or short data file, a cut gzip
// stream, is an IoError naming the file and the problem in one line; nothing is returned
// half read.
//
// NRRD read: `type` int8 … float64 (every spelling of the format); `encoding` raw, gzip,
// ascii (txt, text) and hex (bzip2 is refused with the command to convert it);
// `endian`; `sizes` of a 3-D scalar volume (a 4-D one whose first axis has size 1 too);
// `space directions` and `space origin`, else `spacings`, as the voxel-to-world map;
// `space`, `space units`; `byte skip` (−1: the data is the file's last bytes; with gzip,
// bytes of the inflated stream, as teem counts them) and `line skip` (lines of the file); `data
// file` (one file, relative to the header). Other fields (kinds, centers, axis mins, key:=value
// pairs, comments) are read past.
//
// The raw sidecar, for FILE.raw: FILE.raw.json or FILE.json, e.g.
//   {"sizes": [256, 256, 128], "type": "uint16", "endian": "little",
//    "spacing": [0.5, 0.5, 1.0], "origin": [0, 0, 0]}
// with optional "encoding" ("raw" or "gzip"), "byte skip", "space directions" (three
// vectors, instead of "spacing"), "units" and "data file" (default: the sidecar's name
// without .json, or FILE.raw beside FILE.json).
#include "chiaro/volume/openvdb_io.h"
#include "chiaro/volume/volume.h"

#include <filesystem>
#include <string>

namespace chiaro {

/// Choices for readVolume that only some formats have.
struct VolumeReadOptions {
    /// The grid of an OpenVDB file (volume/openvdb_io.h); empty: "density", else the first
    /// scalar grid. Naming one for another format is an error.
    std::string grid;
    /// Out, for an OpenVDB file: its grids, from the same read (volume/openvdb_io.h).
    std::vector<VdbGridInfo>* vdbGrids = nullptr;
};

/// Reads `path` by its content: an NRRD header (the NRRD000X magic), a JSON sidecar, raw
/// samples with a sidecar beside them, a DICOM file, a folder of DICOM slices
/// (volume/dicom.h), or an OpenVDB file (volume/openvdb_io.h). Throws IoError.
Volume readVolume(const std::filesystem::path& path, const VolumeReadOptions& options = {});

/// Reads an NRRD file (.nrrd, or a detached .nhdr header). Throws IoError.
Volume readNrrd(const std::filesystem::path& path);

/// Reads raw samples described by a JSON sidecar; `path` is either. Throws IoError.
Volume readRawVolume(const std::filesystem::path& path);

/// Writes `v` as an attached NRRD (little-endian), gzip-compressed when `gzip`, with its
/// voxel-to-world map: samples of `storedType` when that is an 8- or 16-bit integer type
/// (rounded and clamped to it: a CT's int16), float32 otherwise. Atomic (a temporary file,
/// then rename).
void writeNrrd(const std::filesystem::path& path, const Volume& v, bool gzip = true);

} // namespace chiaro
