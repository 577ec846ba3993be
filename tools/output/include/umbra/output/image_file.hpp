#pragma once
// Pictures as bytes and as files, through OpenImageIO: PNG and JPEG as 8-bit sRGB, EXR as float
// linear RGB. The bytes in memory (an HTTP body, a data URI) are those the file would hold.

#include "umbra/raytrace/scene_renderer.hpp"

#include <filesystem>
#include <optional>
#include <string_view>
#include <vector>

namespace umbra {

enum class ImageFormat { png, jpeg, exr };

/// The format a file name's extension names (.png, .jpg or .jpeg, .exr, in any case); nullopt for
/// any other.
std::optional<ImageFormat> image_format_of(const std::filesystem::path& file);

/// "image/png", "image/jpeg", "image/x-exr".
std::string_view media_type(ImageFormat format);

/// The image encoded in memory. Throws OutputError with OpenImageIO's message.
std::vector<unsigned char> encode_image(const Image& image, ImageFormat format);

/// Writes `image` to `file`: `.exr` as float linear RGB, anything else as 8-bit sRGB in the format
/// its extension names (PNG, JPEG, or another OpenImageIO writes). Creates the folder. Throws
/// OutputError with OpenImageIO's message.
void write_image(const Image& image, const std::filesystem::path& file);

/// The image as 8-bit sRGB bytes, 3 per pixel (what a PNG or JPEG holds).
std::vector<unsigned char> to_srgb8(const Image& image);

}  // namespace umbra
