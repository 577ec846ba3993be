// libFuzzer target: the CCSDS OEM reader on arbitrary bytes must only ever throw InputError, and
// what it accepts must survive its own writer: parse_oem(write_oem(x)) is accepted too.
#include "fuzz_entry_points.hpp"

#include "umbra/model/error.hpp"
#include "umbra/flight/oem.hpp"

#include <stdexcept>
#include <string>
#include <string_view>

namespace umbra::fuzz {

void oem(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  OemFile parsed;
  try {
    parsed = parse_oem(text, "fuzz.oem");
  } catch (const InputError&) {
    return;
  }
  const std::string written = write_oem(parsed);
  try {
    (void)parse_oem(written, "rewritten.oem");
  } catch (const InputError& e) {
    throw std::logic_error(std::string("write_oem wrote text parse_oem refuses: ") + e.what() + "\n" + written);
  }
}

}  // namespace umbra::fuzz

#ifndef UMBRA_FUZZ_NO_MAIN
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  umbra::fuzz::oem(data, size);
  return 0;
}
#endif
