// libFuzzer target: the TLE reader on arbitrary bytes must only ever throw InputError (TleError
// is one); with and without checksum verification, so mutations get past the checksum.
#include "fuzz_entry_points.hpp"

#include "umbra/flight/tle.hpp"

#include <string_view>

namespace umbra::fuzz {

void tle(const uint8_t* data, size_t size) {
  const std::string_view text = as_text(data, size);
  for (bool verify : {true, false}) {
    TleParseOptions options;
    options.verify_checksum = verify;
    options.source = "fuzz.tle";
    swallow_input_errors([&] { (void)parse_tle_text(text, options); });
  }
}

}  // namespace umbra::fuzz

UMBRA_FUZZ_TARGET(umbra::fuzz::tle);
