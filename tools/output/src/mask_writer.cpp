#include "umbra/output/mask_writer.hpp"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace umbra {

namespace {

void write_image(const std::filesystem::path& file, int width, int height, OIIO::TypeDesc format, const void* pixels) {
  auto out = OIIO::ImageOutput::create(file.string());
  if (!out) throw OutputError(file.string() + ": cannot create image writer: " + OIIO::geterror());
  const OIIO::ImageSpec spec(width, height, 1, format);
  if (!out->open(file.string(), spec)) throw OutputError(file.string() + ": " + out->geterror());
  if (!out->write_image(format, pixels)) throw OutputError(file.string() + ": " + out->geterror());
  if (!out->close()) throw OutputError(file.string() + ": " + out->geterror());
}

}  // namespace

std::vector<std::filesystem::path> write_masks(const Illumination& result, const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw OutputError(dir.string() + ": cannot create folder: " + ec.message());
  std::vector<std::filesystem::path> written;
  std::vector<uint8_t> png;
  std::vector<float> exr;
  for (const PanelIllumination& p : result.panels) {
    const size_t n = static_cast<size_t>(p.cells_u) * static_cast<size_t>(p.cells_v);
    if (p.cell_lit_fraction.size() != n) throw OutputError("panel " + p.name + ": no per-cell result to write");
    // Scanline y = j holds cells (i, j), so j = 0 is the image's top row, as the format promises.
    png.resize(n);
    exr.resize(n);
    for (size_t k = 0; k < n; ++k) {
      const double f = std::clamp(p.cell_lit_fraction[k], 0.0, 1.0);
      png[k] = static_cast<uint8_t>(std::lround(255.0 * f));
      exr[k] = static_cast<float>(f);
    }
    const auto png_file = dir / (p.name + ".png");
    const auto exr_file = dir / (p.name + ".exr");
    write_image(png_file, p.cells_u, p.cells_v, OIIO::TypeDesc::UINT8, png.data());
    write_image(exr_file, p.cells_u, p.cells_v, OIIO::TypeDesc::FLOAT, exr.data());
    written.push_back(png_file);
    written.push_back(exr_file);
  }
  return written;
}

}  // namespace umbra
