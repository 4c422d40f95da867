#ifndef PLANTKIT_DATA_FORMATS_PLY_ENCODING_H_
#define PLANTKIT_DATA_FORMATS_PLY_ENCODING_H_

namespace plantkit {

/// How a PLY body is stored; shared by the mesh and skeleton writers.
enum class PlyEncoding { kAscii, kBinaryLittleEndian };

}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_PLY_ENCODING_H_
