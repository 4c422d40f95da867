// PNG/JPEG decoding (stb_image) and PNG encoding (stb_image_write), both from
// Debian's libstb (linked, not compiled in here).
#include "plantkit/data_formats/texture_image.h"

#include <stb_image.h>
#include <stb_image_write.h>

#include <climits>
#include <cstring>

#include "plantkit/data_formats/atomic_file.h"

namespace plantkit {
namespace {

void AppendBytes(void* context, void* data, int size) {
  static_cast<std::string*>(context)->append(static_cast<const char*>(data),
                                             static_cast<size_t>(size));
}

}  // namespace

bool TextureImage::HasTransparency() const {
  if (channels != 4) return false;
  for (size_t i = 3; i < pixels.size(); i += 4)
    if (pixels[i] < 255) return true;
  return false;
}

TextureImage TextureImage::Blank(int width, int height, int channels) {
  TextureImage image;
  if (width < 1 || height < 1 || width > kMaxTextureDimension ||
      height > kMaxTextureDimension || (channels != 3 && channels != 4))
    return image;
  image.width = width;
  image.height = height;
  image.channels = channels;
  image.pixels.assign(static_cast<size_t>(width) * height * channels, 0);
  return image;
}

bool IsPowerOfTwo(int n) { return n > 0 && (n & (n - 1)) == 0; }

Status EncodePng(const TextureImage& image, std::string* png) {
  if (image.width < 1 || image.height < 1 ||
      image.width > kMaxTextureDimension ||
      image.height > kMaxTextureDimension ||
      (image.channels != 3 && image.channels != 4) ||
      image.pixels.size() !=
          static_cast<size_t>(image.width) * image.height * image.channels)
    return Status::InvalidInput(
        "EncodePng: image of " + std::to_string(image.width) + " x " +
        std::to_string(image.height) + " x " + std::to_string(image.channels) +
        " with " + std::to_string(image.pixels.size()) + " bytes");
  std::string out;
  // Filters on every row and the strongest deflate: textures are written
  // once and read many times.
  stbi_write_png_compression_level = 9;
  stbi_write_force_png_filter = -1;
  if (!stbi_write_png_to_func(AppendBytes, &out, image.width, image.height,
                              image.channels, image.pixels.data(),
                              image.width * image.channels))
    return Status::Internal("EncodePng: the PNG encoder failed");
  *png = std::move(out);
  return Status::Ok();
}

std::string ImageMimeType(const std::string& bytes) {
  static const char kPng[] = "\x89PNG\r\n\x1a\n";
  if (bytes.size() >= 8 && std::memcmp(bytes.data(), kPng, 8) == 0)
    return "image/png";
  if (bytes.size() >= 3 && static_cast<unsigned char>(bytes[0]) == 0xFF &&
      static_cast<unsigned char>(bytes[1]) == 0xD8 &&
      static_cast<unsigned char>(bytes[2]) == 0xFF)
    return "image/jpeg";
  return "";
}

Status DecodeImage(const std::string& bytes,
                   const std::string& source,
                   TextureImage* image) {
  if (ImageMimeType(bytes).empty())
    return Status::InvalidInput(source +
                                ": not a PNG or JPEG image (bad signature)");
  if (bytes.size() > static_cast<size_t>(INT_MAX))
    return Status::InvalidInput(source + ": image file too large");
  const auto* data = reinterpret_cast<const stbi_uc*>(bytes.data());
  const int length = static_cast<int>(bytes.size());
  int w = 0, h = 0, c = 0;
  // The header first, so a huge declared size is refused before decoding.
  if (!stbi_info_from_memory(data, length, &w, &h, &c))
    return Status::InvalidInput(source + ": cannot read the image header (" +
                                stbi_failure_reason() + ")");
  if (w < 1 || h < 1 || w > kMaxTextureDimension || h > kMaxTextureDimension)
    return Status::InvalidInput(
        source + ": image of " + std::to_string(w) + " x " + std::to_string(h) +
        " pixels (at most " + std::to_string(kMaxTextureDimension) +
        " a side)");
  const int channels = (c == 2 || c == 4) ? 4 : 3;
  stbi_uc* pixels = stbi_load_from_memory(data, length, &w, &h, &c, channels);
  if (!pixels)
    return Status::InvalidInput(source + ": cannot decode the image (" +
                                stbi_failure_reason() + ")");
  TextureImage out;
  out.width = w;
  out.height = h;
  out.channels = channels;
  out.pixels.assign(pixels, pixels + static_cast<size_t>(w) * h * channels);
  stbi_image_free(pixels);
  *image = std::move(out);
  return Status::Ok();
}

Status ReadImageFile(const std::string& path,
                     TextureImage* image,
                     std::string* bytes) {
  std::string contents;
  Status s = ReadFileToString(path, &contents);
  if (!s.ok()) return s;
  s = DecodeImage(contents, path, image);
  if (!s.ok()) return s;
  if (bytes) *bytes = std::move(contents);
  return Status::Ok();
}

}  // namespace plantkit
