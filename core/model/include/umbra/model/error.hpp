#pragma once
// One error type for bad user input, carrying where the input is (file, key path or line), and an
// always-on invariant check for internal errors. Exceptions are thrown only at the edges (parsing,
// file import, the CLI); the per-cell and per-step loops do not throw.

#include <sstream>
#include <stdexcept>
#include <string>

namespace umbra {

/// Bad input from the user: a file, a location inside it and what is wrong.
/// what() reads "file: location: message", the form the CLI prints on one line.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string location, std::string message);

  const std::string& file() const { return file_; }
  /// Key path (`panels[0].cells[1]`) or `line N` / `line N, column M`; may be empty.
  const std::string& location() const { return location_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  std::string location_;
  std::string message_;
};

/// A result could not be written (unwritable folder, full disk): the user's environment, not a bug.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The storage failed under a write: no space left, a quota or file size limit, an I/O error.
/// Unlike a folder that cannot be written (an OutputError the user fixes by naming another), what
/// was written before stays, and an interrupted run resumes once there is room.
class StorageError : public OutputError {
 public:
  using OutputError::OutputError;
};

/// A broken internal invariant: a bug in Umbra, never the user's input.
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

namespace detail {
[[noreturn]] void check_failed(const char* expr, const char* file, int line, const std::string& detail);
}  // namespace detail

}  // namespace umbra

/// Always-on invariant check; throws InternalError naming the expression and the source line.
#define UMBRA_CHECK(cond)                                                      \
  do {                                                                         \
    if (!(cond)) ::umbra::detail::check_failed(#cond, __FILE__, __LINE__, {}); \
  } while (false)

/// Invariant check that prints both sides of a comparison on failure.
#define UMBRA_CHECK_OP(a, op, b)                                                                   \
  do {                                                                                             \
    const auto& umbra_check_a_ = (a);                                                              \
    const auto& umbra_check_b_ = (b);                                                              \
    if (!(umbra_check_a_ op umbra_check_b_)) {                                                     \
      std::ostringstream umbra_check_os_;                                                          \
      umbra_check_os_ << umbra_check_a_ << " vs " << umbra_check_b_;                               \
      ::umbra::detail::check_failed(#a " " #op " " #b, __FILE__, __LINE__, umbra_check_os_.str()); \
    }                                                                                              \
  } while (false)
