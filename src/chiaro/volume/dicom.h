#pragma once
// DICOM series through GDCM (Debian's libgdcm-dev): a folder of single-frame slices (CT, MR,
// any image storage), or one multi-frame file. Slices are sorted by their position along the
// slice normal (row × column cosines), not by name or instance number; their spacing is the
// positions' step, which must be even (a gap, a missing slice, is refused rather than drawn
// stretched). Samples are the stored values times Rescale Slope plus Rescale Intercept
// (Hounsfield units for CT), in float. World space is the patient's LPS in mm, from Image
// Position / Orientation (Patient) and Pixel Spacing.
#include "chiaro/volume/volume.h"

#include <filesystem>

namespace chiaro {

/// The series in folder `path`, or the image file `path`. Throws IoError naming the file or
/// folder: no DICOM images, more than one series, slices of different sizes or orientations,
/// uneven spacing, colour images, a file GDCM cannot decode.
Volume readDicom(const std::filesystem::path& path);

/// Whether `path` is a DICOM file (the "DICM" preamble at byte 128).
bool isDicomFile(const std::filesystem::path& path);

} // namespace chiaro
