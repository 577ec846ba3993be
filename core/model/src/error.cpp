#include "umbra/model/error.hpp"

namespace umbra {

namespace {
std::string compose(const std::string& file, const std::string& location, const std::string& message) {
  std::string text = file.empty() ? std::string("<input>") : file;
  if (!location.empty()) text += ": " + location;
  return text + ": " + message;
}
}  // namespace

InputError::InputError(std::string file, std::string location, std::string message)
    : std::runtime_error(compose(file, location, message)),
      file_(std::move(file)),
      location_(std::move(location)),
      message_(std::move(message)) {}

namespace detail {
void check_failed(const char* expr, const char* file, int line, const std::string& detail) {
  std::string text = std::string("internal check failed: ") + expr + " at " + file + ":" + std::to_string(line);
  if (!detail.empty()) text += " (" + detail + ")";
  throw InternalError(text);
}
}  // namespace detail

}  // namespace umbra
