#pragma once
// Equality of whole files and buffers that says where they differ. EXPECT_TRUE(a == b) says only
// "false", and EXPECT_EQ prints both sides whole (or their first few dozen elements), which for a
// 5 MB CSV or a 65536-cell mask hides the one line or cell that matters. These report the first
// difference: its line (both lines shown) for text, its byte offset for binary data, its index for
// a vector of values.
//
//   EXPECT_TRUE(test::same_text(read_file(a), read_file(b)));

#include <gtest/gtest.h>

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace umbra::test {

/// The bytes of a file, as they are (binary mode); empty if it cannot be read.
std::string read_file(const std::filesystem::path& path);

/// Success if a == b; otherwise the first line (1-based, split at '\n') where they differ, both
/// lines quoted with escapes (so a stray '\r' or a missing final newline shows), and the line counts.
::testing::AssertionResult same_text(std::string_view a, std::string_view b);

/// Success if a == b; otherwise the offset of the first differing byte, both bytes, and the sizes.
::testing::AssertionResult same_bytes(std::string_view a, std::string_view b);

/// Success if the vectors are equal element for element (operator==: 0.0 == -0.0, NaN != NaN);
/// otherwise the sizes, or how many elements differ and the first, by index, with both values.
template <class T>
::testing::AssertionResult same_values(const std::vector<T>& a, const std::vector<T>& b) {
  if (a.size() != b.size()) {
    return ::testing::AssertionFailure() << "sizes differ: " << a.size() << " and " << b.size();
  }
  size_t first = a.size(), count = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i] == b[i]) continue;
    if (count++ == 0) first = i;
  }
  if (count == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << count << " of " << a.size() << " elements differ, the first at index "
                                       << first << ": " << ::testing::PrintToString(a[first]) << " vs "
                                       << ::testing::PrintToString(b[first]);
}

}  // namespace umbra::test
