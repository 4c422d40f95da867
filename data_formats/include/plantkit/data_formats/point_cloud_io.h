#ifndef PLANTKIT_DATA_FORMATS_POINT_CLOUD_IO_H_
#define PLANTKIT_DATA_FORMATS_POINT_CLOUD_IO_H_

// Readers for scanned point clouds: XYZ/TXT/CSV text, PLY (ascii and binary)
// and PCD (ascii and binary). Plain parsers, no PCL I/O (which pulls VTK).

#include <string>

#include "plantkit/data_formats/digitizer_text.h"
#include "plantkit/data_formats/point_cloud.h"
#include "plantkit/data_formats/status.h"

namespace plantkit {

struct PointCloudReadOptions {
  /// Unit of the coordinates in the file; positions are converted to metres.
  /// Scanner exports are usually metres; PRBonn-style plant scans mm.
  LengthUnit unit = LengthUnit::kMetre;
  /// Reject files with more points than this (protects against a corrupt
  /// header announcing billions).
  int64_t max_points = 100000000;

  bool IsValid(std::string* error) const;
};

/// Text clouds: one point per line, numbers separated by blanks, commas or
/// semicolons; '#' and '//' comments. An optional header line of column names
/// (x y z nx ny nz r g b / red green blue, others kept as scalars). Without a
/// header: 3 columns x y z; 6 columns x y z + r g b when all three are
/// integers in [0, 255] on every line, else x y z + normals; other counts:
/// x y z then scalars "field3", "field4", ...
Status ParseXyzCloud(const std::string& text,
                     const std::string& source_name,
                     const PointCloudReadOptions& options,
                     PointCloud* cloud);
/// PLY: the "vertex" element's x y z, nx ny nz, red green blue [alpha] and
/// other scalar properties; other elements are skipped.
Status ParsePlyCloud(const std::string& bytes,
                     const std::string& source_name,
                     const PointCloudReadOptions& options,
                     PointCloud* cloud);
/// PCD v0.7 (and 0.6): DATA ascii or binary (binary_compressed is reported as
/// unsupported). Fields x y z, normal_x.., rgb/rgba (packed), others as
/// scalars. Points with NaN coordinates (organized clouds) are dropped.
Status ParsePcdCloud(const std::string& bytes,
                     const std::string& source_name,
                     const PointCloudReadOptions& options,
                     PointCloud* cloud);

/// ASPRS LAS 1.0-1.4, uncompressed point data formats 0-10 (the format must be
/// defined for the file's minor version; longer records with extra bytes are
/// accepted). Positions = integer * scale + offset, then `unit` to metres
/// (georeferenced offsets kept; the skeleton recentres). Scalars "intensity"
/// and "classification"; colours of formats 2, 3, 5, 7, 8, 10 (16-bit, or
/// 8-bit values stored in 16 bits). Compressed LAZ (point format bit 7 or 6)
/// is refused: "compressed LAS (LAZ) is not supported; decompress it with
/// laszip". Variable-length records are skipped (no CRS is interpreted).
Status ParseLasCloud(const std::string& bytes,
                     const std::string& source_name,
                     const PointCloudReadOptions& options,
                     PointCloud* cloud);

/// Reads a cloud by extension: .xyz .txt .csv .pts .asc, .ply, .pcd, .las
/// (.laz is refused with the laszip hint).
Status ReadPointCloud(const std::string& path,
                      const PointCloudReadOptions& options,
                      PointCloud* cloud);

}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_POINT_CLOUD_IO_H_
