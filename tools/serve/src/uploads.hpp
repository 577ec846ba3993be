#pragma once
// Files a client sends ahead of a scenario (POST /files): DATA/files/{id} with DATA/files/{id}.json
// naming the file ("bus.glb", whose extension gives a mesh its format). A scenario names one as
// "file": "upload:ID" (or by its URL, "/files/ID"); the service's FileResolver turns exactly that
// into the bytes and refuses every other reference, so no scenario can make the server read a
// file of its own, nor fetch one from elsewhere.

#include "umbra/scenario/scenario.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace umbra::serve {

struct Upload {
  std::string id;
  std::string name;
  std::size_t bytes = 0;
};

class UploadStore {
 public:
  /// Creates DATA/files. Throws OutputError.
  explicit UploadStore(const std::filesystem::path& data_dir);

  /// Stores `bytes` under a new id. `name` (may be empty) must be a plain file name.
  Upload add(const std::string& bytes, const std::string& name);
  std::optional<Upload> find(const std::string& id) const;
  /// Deletes the upload (its file, then its name). False when there is none.
  bool remove(const std::string& id) const;
  /// Every upload on disk.
  std::vector<Upload> all() const;
  /// The resolver of scenarios that arrive over HTTP: this server's uploads only, named
  /// "upload:ID", "/files/ID" or `base` + "/files/ID" (base: "http://HOST:PORT", as the client
  /// reached the server).
  FileResolver resolver(const std::string& base = "") const;

 private:
  std::filesystem::path dir_;
};

}  // namespace umbra::serve
