// libFuzzer target: the TLE reader on arbitrary bytes must only ever throw InputError (TleError
// is one); with and without checksum verification, so mutations get past the checksum.
#include "fuzz_entry_points.hpp"

#include "umbra/model/error.hpp"
#include "umbra/flight/tle.hpp"

#include <string_view>

namespace umbra::fuzz {

void tle(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  for (bool verify : {true, false}) {
    TleParseOptions options;
    options.verify_checksum = verify;
    options.source = "fuzz.tle";
    try {
      (void)parse_tle_text(text, options);
    } catch (const InputError&) {
    }
  }
}

}  // namespace umbra::fuzz

#ifndef UMBRA_FUZZ_NO_MAIN
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  umbra::fuzz::tle(data, size);
  return 0;
}
#endif
