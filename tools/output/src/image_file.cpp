#include "umbra/output/image_file.hpp"

#include "umbra/model/error.hpp"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

namespace umbra {

namespace {

// sRGB transfer function (IEC 61966-2-1): PNGs are viewed as sRGB, the renderer works in linear light.
float linear_to_srgb(float c) {
  c = std::clamp(c, 0.0f, 1.0f);
  return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

// Each format's file extension (which picks OpenImageIO's writer) and media type.
struct FormatName {
  ImageFormat format;
  const char* extension;
  const char* media_type;
};
constexpr FormatName kFormats[] = {{ImageFormat::png, "png", "image/png"},
                                   {ImageFormat::jpeg, "jpg", "image/jpeg"},
                                   {ImageFormat::exr, "exr", "image/x-exr"}};

const FormatName& name_of(ImageFormat format) {
  for (const FormatName& f : kFormats) {
    if (f.format == format) return f;
  }
  return kFormats[0];
}

std::string lower_extension(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// Opens `out` on `name` (whose extension chose the writer), writes the pixels and closes it: the
// one encoding behind both the file and the bytes. `what` names the target in errors.
void write_pixels(OIIO::ImageOutput& out, const Image& image, bool exr, const std::string& name,
                  const std::string& what) {
  OIIO::ImageSpec spec(image.width, image.height, 3, exr ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
  if (!exr) spec.attribute("oiio:ColorSpace", "sRGB");
  if (!out.open(name, spec)) throw OutputError(what + ": " + out.geterror());
  bool ok = false;
  if (exr) {
    ok = out.write_image(OIIO::TypeDesc::FLOAT, image.rgb.data());
  } else {
    const std::vector<unsigned char> bytes = to_srgb8(image);
    ok = out.write_image(OIIO::TypeDesc::UINT8, bytes.data());
  }
  if (!ok) throw OutputError(what + ": " + out.geterror());
  if (!out.close()) throw OutputError(what + ": " + out.geterror());
}

}  // namespace

std::optional<ImageFormat> image_format_of(const std::filesystem::path& file) {
  const std::string ext = lower_extension(file);
  if (ext == ".jpeg") return ImageFormat::jpeg;
  for (const FormatName& f : kFormats) {
    if (ext == std::string(".") + f.extension) return f.format;
  }
  return std::nullopt;
}

std::string_view media_type(ImageFormat format) { return name_of(format).media_type; }

std::vector<unsigned char> to_srgb8(const Image& image) {
  std::vector<unsigned char> bytes(image.rgb.size());
  for (size_t k = 0; k < bytes.size(); ++k) {
    bytes[k] = static_cast<unsigned char>(std::lround(255.0f * linear_to_srgb(image.rgb[k])));
  }
  return bytes;
}

std::vector<unsigned char> encode_image(const Image& image, ImageFormat format) {
  // The writer is chosen by this name's extension and writes into the vector, not a file.
  const std::string name = std::string("image.") + name_of(format).extension;
  const std::string what = std::string(media_type(format)) + " in memory";
  std::vector<unsigned char> bytes;
  OIIO::Filesystem::IOVecOutput memory(bytes);
  auto out = OIIO::ImageOutput::create(name, &memory);
  if (!out) throw OutputError(what + ": cannot create image writer: " + OIIO::geterror());
  write_pixels(*out, image, format == ImageFormat::exr, name, what);
  return bytes;
}

void write_image(const Image& image, const std::filesystem::path& file) {
  if (file.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(file.parent_path(), ec);
    if (ec) throw OutputError(file.parent_path().string() + ": cannot create folder: " + ec.message());
  }
  auto out = OIIO::ImageOutput::create(file.string());
  if (!out) throw OutputError(file.string() + ": cannot create image writer: " + OIIO::geterror());
  write_pixels(*out, image, lower_extension(file) == ".exr", file.string(), file.string());
}

}  // namespace umbra
