#include "support/compare.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <sstream>

namespace umbra::test {

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

::testing::AssertionResult same_text(std::string_view a, std::string_view b) {
  if (a == b) return ::testing::AssertionSuccess();
  const auto line_count = [](std::string_view s) {
    return std::count(s.begin(), s.end(), '\n') + (s.empty() || s.back() == '\n' ? 0 : 1);
  };
  size_t line = 1, start = 0;
  for (size_t i = 0; i < std::min(a.size(), b.size()) && a[i] == b[i]; ++i) {
    if (a[i] == '\n') {
      ++line;
      start = i + 1;
    }
  }
  const auto line_at = [start](std::string_view s) {
    if (start >= s.size()) return std::string("(end of text)");
    const size_t end = s.find('\n', start);
    return ::testing::PrintToString(
        std::string(s.substr(start, end == std::string_view::npos ? end : end - start + 1)));
  };
  return ::testing::AssertionFailure() << "texts differ first at line " << line << " (of " << line_count(a) << " and "
                                       << line_count(b) << " lines):\n  first:  " << line_at(a)
                                       << "\n  second: " << line_at(b);
}

::testing::AssertionResult same_bytes(std::string_view a, std::string_view b) {
  if (a == b) return ::testing::AssertionSuccess();
  const size_t n = std::min(a.size(), b.size());
  const size_t at = static_cast<size_t>(std::mismatch(a.begin(), a.begin() + n, b.begin()).first - a.begin());
  const auto byte = [at](std::string_view s) {
    if (at >= s.size()) return std::string("(end)");
    std::ostringstream os;
    os << "0x" << std::hex << static_cast<int>(static_cast<unsigned char>(s[at]));
    return os.str();
  };
  return ::testing::AssertionFailure() << "buffers of " << a.size() << " and " << b.size()
                                       << " bytes differ first at offset " << at << ": " << byte(a) << " vs "
                                       << byte(b);
}

}  // namespace umbra::test
