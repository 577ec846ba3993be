// libFuzzer target: the CCSDS AEM reader on arbitrary bytes must only ever throw InputError, and
// what it accepts must survive its own writer: parse_aem(write_aem(x)) is accepted too.
#include "fuzz_entry_points.hpp"

#include "umbra/model/error.hpp"
#include "umbra/flight/aem.hpp"

#include <stdexcept>
#include <string>
#include <string_view>

namespace umbra::fuzz {

void aem(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  AemFile parsed;
  try {
    parsed = parse_aem(text, "fuzz.aem");
  } catch (const InputError&) {
    return;
  }
  const std::string written = write_aem(parsed);
  try {
    (void)parse_aem(written, "rewritten.aem");
  } catch (const InputError& e) {
    throw std::logic_error(std::string("write_aem wrote text parse_aem refuses: ") + e.what() + "\n" + written);
  }
}

}  // namespace umbra::fuzz

#ifndef UMBRA_FUZZ_NO_MAIN
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  umbra::fuzz::aem(data, size);
  return 0;
}
#endif
