#ifndef PLANTKIT_DATA_FORMATS_TEXTURE_IMAGE_H_
#define PLANTKIT_DATA_FORMATS_TEXTURE_IMAGE_H_

/// \file
/// 8-bit images for textures: decoded pixels (what the procedural generator
/// draws and what a PNG/JPEG file decodes to) and their PNG encoding (what the
/// glTF and OBJ writers store). PNG and JPEG are read with stb_image from
/// Debian's libstb-dev, PNG is written with stb_image_write; the library stays
/// inside texture_image.cc.
///
/// Pixel layout: row-major, the top row of the picture first (as PNG stores
/// it), `channels` bytes per pixel (3 RGB or 4 RGBA), colour values sRGB
/// encoded (what glTF's baseColorTexture and image viewers expect), alpha
/// linear. A texture coordinate (u, v) with the origin at the bottom left
/// (plantkit, OBJ) samples column u * width and row (1 - v) * height.

#include <cstdint>
#include <string>
#include <vector>

#include "plantkit/data_formats/status.h"

namespace plantkit {

/// Largest width or height a decoded or generated image may have.
constexpr int kMaxTextureDimension = 8192;

struct TextureImage {
  int width = 0;
  int height = 0;
  int channels = 4;                  ///< 3 (RGB) or 4 (RGBA)
  std::vector<std::uint8_t> pixels;  ///< width * height * channels bytes

  bool empty() const { return pixels.empty(); }
  /// True when the image has an alpha channel with any value below 255.
  bool HasTransparency() const;
  /// A zero image of that size (checked against kMaxTextureDimension).
  static TextureImage Blank(int width, int height, int channels);
  std::uint8_t* At(int x, int y) {
    return pixels.data() + (static_cast<size_t>(y) * width + x) * channels;
  }
  const std::uint8_t* At(int x, int y) const {
    return pixels.data() + (static_cast<size_t>(y) * width + x) * channels;
  }
};

/// True when n is a power of two (1, 2, 4, ...).
bool IsPowerOfTwo(int n);

/// PNG bytes of `image`. InvalidInput for an empty or inconsistent image.
Status EncodePng(const TextureImage& image, std::string* png);

/// Decodes PNG or JPEG bytes (8-bit; 16-bit PNGs are reduced to 8 bits).
/// `source` names the data in errors ("apple.json: /branch_types/0/texture:
/// bark.png"). InvalidInput when the bytes are neither, or the image is
/// larger than kMaxTextureDimension on a side.
Status DecodeImage(const std::string& bytes,
                   const std::string& source,
                   TextureImage* image);

/// "image/png" or "image/jpeg" from the first bytes (the signature); "" for
/// anything else.
std::string ImageMimeType(const std::string& bytes);

/// Reads and decodes a PNG or JPEG file; `bytes` (may be null) receives the
/// file as read, so a writer can embed it without re-encoding.
Status ReadImageFile(const std::string& path,
                     TextureImage* image,
                     std::string* bytes = nullptr);

}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_TEXTURE_IMAGE_H_
