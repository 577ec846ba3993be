// libFuzzer target: the mesh reader the product uses (Assimp, from memory, as the service reads an
// inline mesh) on arbitrary bytes must only ever throw InputError. The first byte picks the format
// Assimp is told to expect, so one corpus exercises every importer the scenario accepts.
#include "fuzz_entry_points.hpp"

#include "umbra/scenario/mesh_import.hpp"

#include <array>
#include <string_view>

namespace umbra::fuzz {

void mesh(const uint8_t* data, size_t size) {
  static constexpr std::array<const char*, 5> kFormats = {"obj", "stl", "ply", "gltf", "glb"};
  if (size == 0) return;
  const char* format = kFormats[data[0] % kFormats.size()];
  const std::string_view bytes = as_text(data + 1, size - 1);
  swallow_input_errors([&] { (void)load_mesh_parts_from_memory(bytes, format, "fuzz-input", 1.0); });
}

}  // namespace umbra::fuzz

UMBRA_FUZZ_TARGET(umbra::fuzz::mesh);
