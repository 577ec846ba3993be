#include "uploads.hpp"

#include "umbra/model/output_file.hpp"
#include "job_store.hpp"
#include "umbra/model/error.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <random>

namespace umbra::serve {

UploadStore::UploadStore(const std::filesystem::path& data_dir) : dir_(data_dir / "files") {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw OutputError("cannot create the data folder " + dir_.string() + ": " + ec.message());
}

Upload UploadStore::add(const std::string& bytes, const std::string& name) {
  if (name.find('/') != std::string::npos || name.find('\\') != std::string::npos || name == "." || name == "..") {
    throw InputError("name", "", "must be a plain file name such as bus.glb, not a path");
  }
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  char id[33];
  std::snprintf(id, sizeof id, "%016llx%016llx", static_cast<unsigned long long>(rng()),
                static_cast<unsigned long long>(rng()));
  Upload u{id, name, bytes.size()};
  write_file_atomically(dir_ / u.id, bytes);
  write_file_atomically(dir_ / (u.id + ".json"), nlohmann::json{{"name", name}, {"bytes", u.bytes}}.dump());
  return u;
}

std::optional<Upload> UploadStore::find(const std::string& id) const {
  if (!JobStore::valid_id(id)) return std::nullopt;
  const auto meta = read_whole_file(dir_ / (id + ".json"));
  if (!meta) return std::nullopt;
  try {
    const nlohmann::json j = nlohmann::json::parse(*meta);
    return Upload{id, j.at("name").get<std::string>(), j.at("bytes").get<std::size_t>()};
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

FileResolver UploadStore::resolver() const {
  return [this](const std::string& reference, std::string_view kind) {
    constexpr std::string_view kPrefix = "upload:";
    if (reference.rfind(kPrefix, 0) != 0) {
      throw InputError("", "",
                       "the service reads no files of its own: send the " + std::string(kind) +
                           " inline (" + (kind == "mesh" ? "\"data_base64\" with \"format\"" : "\"text\"") +
                           ") or upload it (POST /files) and name it \"upload:ID\"");
    }
    const std::string id = reference.substr(kPrefix.size());
    const auto upload = find(id);
    if (!upload) throw InputError("", "", "no upload '" + id + "' (POST /files returns the id)");
    ResolvedFile r;
    r.bytes = read_whole_file(dir_ / id);
    if (!r.bytes) throw InputError("", "", "upload '" + id + "' cannot be read");
    r.display = upload->name.empty() ? reference : reference + " (" + upload->name + ")";
    const std::string ext = std::filesystem::path(upload->name).extension().string();
    r.format = ext.size() > 1 ? ext.substr(1) : "";
    if (kind == "mesh" && r.format.empty()) {
      throw InputError("", "", "upload '" + id + "' has no file name with an extension (POST /files?name=bus.glb)");
    }
    return r;
  };
}

}  // namespace umbra::serve
