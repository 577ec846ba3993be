#pragma once
// The fuzzed entry points, shared by the libFuzzer targets (tests/fuzz/fuzz_*.cpp) and the
// regression test that replays their past crashes (tests/fuzz_regressions_test.cpp), so a crash
// input goes through exactly the same code in both.
//
// Contract of every entry point: on any input it returns normally or throws umbra::InputError.
// Anything else (another exception, a sanitizer report, a hang, a broken property) is a bug.

#include "umbra/model/error.hpp"

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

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
/// An HTTP request to `umbra serve`: Beast's parser, then the execution body of the process its
/// target names (umbra::serve::parse_execution), with every file reference refused.
void serve_request(const uint8_t* data, size_t size);

/// Runs fn(), taking an InputError as the input's refusal, the one outcome the contract allows
/// besides success. True if fn returned, false if it refused; anything else propagates.
template <class Fn>
bool swallow_input_errors(Fn&& fn) {
  try {
    fn();
    return true;
  } catch (const InputError&) {
    return false;
  }
}

/// The bytes as text.
inline std::string_view as_text(const uint8_t* data, size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

/// The writer's half of a reader's contract: what parse(text, name) accepts, write() writes as text
/// that parse accepts again. `kind` ("oem", "aem") names the pair in the files and the message.
template <class Parse, class Write>
void check_rewrite_reparses(std::string_view text, const char* kind, Parse parse, Write write) {
  const std::string ext = kind;
  decltype(parse(text, std::string())) parsed;
  if (!swallow_input_errors([&] { parsed = parse(text, "fuzz." + ext); })) return;
  const std::string written = write(parsed);
  try {
    (void)parse(written, "rewritten." + ext);
  } catch (const InputError& e) {
    throw std::logic_error("write_" + ext + " wrote text parse_" + ext + " refuses: " + e.what() + "\n" + written);
  }
}

}  // namespace umbra::fuzz

// The libFuzzer entry point of a target, calling `entry` (one of the functions above). Left out
// where UMBRA_FUZZ_NO_MAIN is defined: the regression test links all six targets into one program
// and calls the entry points itself. Write it at namespace scope with a semicolon after it.
#ifdef UMBRA_FUZZ_NO_MAIN
#define UMBRA_FUZZ_TARGET(entry) static_assert(true, "")
#else
#define UMBRA_FUZZ_TARGET(entry)                                            \
  extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) { \
    entry(data, size);                                                      \
    return 0;                                                               \
  }                                                                         \
  static_assert(true, "")
#endif
