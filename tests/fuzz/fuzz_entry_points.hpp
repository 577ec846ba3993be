#pragma once
// The fuzzed entry points, shared by the libFuzzer targets (tests/fuzz/fuzz_*.cpp) and the
// regression test that replays their past crashes (tests/fuzz_regressions_test.cpp), so a crash
// input goes through exactly the same code in both.
//
// Contract of every entry point: on any input it returns normally or throws umbra::InputError.
// Anything else (another exception, a sanitizer report, a hang, a broken property) is a bug.

#include <cstddef>
#include <cstdint>

namespace umbra::fuzz {

/// umbra::parse_scenario on the bytes as JSON text; relative mesh paths resolve in an empty folder.
void scenario(const uint8_t* data, size_t size);
/// umbra::load_mesh_parts_from_memory (Assimp) on the bytes; the first byte picks the format.
void mesh(const uint8_t* data, size_t size);
/// Random polygons from the bytes through the 2D clipping core, checked against Clipper 6.
/// Throws std::logic_error when a property fails (so both harnesses report it).
void clip(const uint8_t* data, size_t size);
/// umbra::parse_tle_text on the bytes, with and without checksum verification.
void tle(const uint8_t* data, size_t size);
/// umbra::parse_oem / parse_aem on the bytes; what they accept must re-parse after write_oem/aem.
void oem(const uint8_t* data, size_t size);
void aem(const uint8_t* data, size_t size);

}  // namespace umbra::fuzz
