#include "plantkit/data_formats/texture_image.h"

#include <gtest/gtest.h>
#include <stb_image_write.h>

#include <cstring>

namespace plantkit {
namespace {

TextureImage Gradient(int w, int h, int channels) {
  TextureImage image = TextureImage::Blank(w, h, channels);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = image.At(x, y);
      p[0] = static_cast<std::uint8_t>(x * 255 / (w - 1));
      p[1] = static_cast<std::uint8_t>(y * 255 / (h - 1));
      p[2] = static_cast<std::uint8_t>((x * 7 + y * 13) & 255);
      if (channels == 4) p[3] = (x + y) % 3 == 0 ? 0 : 255;
    }
  return image;
}

void AppendTo(void* context, void* data, int size) {
  static_cast<std::string*>(context)->append(static_cast<char*>(data), size);
}

TEST(TextureImage, PngRoundTripKeepsEveryPixel) {
  for (int channels : {3, 4}) {
    const TextureImage image = Gradient(32, 16, channels);
    std::string png;
    ASSERT_TRUE(EncodePng(image, &png).ok());
    EXPECT_EQ(ImageMimeType(png), "image/png");
    TextureImage back;
    ASSERT_TRUE(DecodeImage(png, "mem.png", &back).ok());
    EXPECT_EQ(back.width, 32);
    EXPECT_EQ(back.height, 16);
    EXPECT_EQ(back.channels, channels);
    EXPECT_EQ(back.pixels, image.pixels);
    EXPECT_EQ(back.HasTransparency(), channels == 4);
  }
}

TEST(TextureImage, JpegDecodesCloseToTheEncodedPicture) {
  const TextureImage image = Gradient(16, 16, 3);
  std::string jpeg;
  ASSERT_TRUE(stbi_write_jpg_to_func(AppendTo, &jpeg, 16, 16, 3,
                                     image.pixels.data(), 100));
  EXPECT_EQ(ImageMimeType(jpeg), "image/jpeg");
  TextureImage back;
  ASSERT_TRUE(DecodeImage(jpeg, "mem.jpg", &back).ok());
  ASSERT_EQ(back.pixels.size(), image.pixels.size());
  EXPECT_EQ(back.channels, 3);
  double error = 0;
  for (size_t i = 0; i < image.pixels.size(); ++i)
    error += std::abs(int(back.pixels[i]) - int(image.pixels[i]));
  EXPECT_LT(error / image.pixels.size(), 12.0);  // lossy, quality 100
}

TEST(TextureImage, BadBytesNameTheSource) {
  TextureImage image;
  Status s = DecodeImage("GIF89a....", "apple.json: bark.gif", &image);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("apple.json: bark.gif"), std::string::npos);
  EXPECT_NE(s.message().find("not a PNG or JPEG"), std::string::npos);

  std::string png;
  ASSERT_TRUE(EncodePng(Gradient(8, 8, 3), &png).ok());
  for (size_t cut : {8ul, 20ul, 40ul, png.size() - 12}) {
    s = DecodeImage(png.substr(0, cut), "cut.png", &image);
    EXPECT_FALSE(s.ok()) << cut;
    EXPECT_NE(s.message().find("cut.png"), std::string::npos);
  }
}

TEST(TextureImage, HugeDeclaredSizeIsRefusedBeforeDecoding) {
  std::string png;
  ASSERT_TRUE(EncodePng(Gradient(8, 8, 3), &png).ok());
  // IHDR width at bytes 16..19 (big endian): 100000 pixels.
  const unsigned char width[4] = {0x00, 0x01, 0x86, 0xA0};
  std::memcpy(&png[16], width, 4);
  TextureImage image;
  const Status s = DecodeImage(png, "huge.png", &image);
  EXPECT_FALSE(s.ok());
  EXPECT_TRUE(image.empty());
}

TEST(TextureImage, EncodeRefusesInconsistentImages) {
  TextureImage image = Gradient(8, 8, 4);
  image.pixels.pop_back();
  std::string png;
  EXPECT_FALSE(EncodePng(image, &png).ok());
  EXPECT_FALSE(EncodePng(TextureImage(), &png).ok());
  EXPECT_TRUE(TextureImage::Blank(0, 4, 3).empty());
  EXPECT_TRUE(TextureImage::Blank(4, 4, 2).empty());
  EXPECT_TRUE(IsPowerOfTwo(256));
  EXPECT_FALSE(IsPowerOfTwo(96));
  EXPECT_FALSE(IsPowerOfTwo(0));
}

}  // namespace
}  // namespace plantkit
