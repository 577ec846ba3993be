#include "uploads.hpp"

#include "atomic_file.hpp"
#include "job_store.hpp"
#include "text.hpp"
#include "umbra/model/error.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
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
  // Checked before anything is written: the name goes into the JSON beside the file.
  if (!valid_utf8(name) || std::any_of(name.begin(), name.end(), [](char c) {
        return static_cast<unsigned char>(c) < 0x20 || c == 0x7f;
      })) {
    throw InputError("name", "", "must be UTF-8 text without control characters");
  }
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  char id[33];
  std::snprintf(id, sizeof id, "%016llx%016llx", static_cast<unsigned long long>(rng()),
                static_cast<unsigned long long>(rng()));
  Upload u{id, name, bytes.size()};
  try {
    write_file_atomically(dir_ / u.id, bytes);
    write_file_atomically(dir_ / (u.id + ".json"), nlohmann::json{{"name", name}, {"bytes", u.bytes}}.dump());
  } catch (...) {
    // Both or neither: a file without its name is an orphan nothing lists.
    std::error_code ec;
    std::filesystem::remove(dir_ / u.id, ec);
    std::filesystem::remove(dir_ / (u.id + ".json"), ec);
    throw;
  }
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

bool UploadStore::remove(const std::string& id) const {
  if (!find(id)) return false;
  std::error_code ec;
  std::filesystem::remove(dir_ / id, ec);
  std::filesystem::remove(dir_ / (id + ".json"), ec);
  return true;
}

std::vector<Upload> UploadStore::all() const {
  std::vector<Upload> list;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir_, ec)) {
    if (entry.path().extension() != ".json") continue;
    if (auto u = find(entry.path().stem().string())) list.push_back(std::move(*u));
  }
  return list;
}

FileResolver UploadStore::resolver(const std::string& base) const {
  return [this, base](const std::string& reference, std::string_view kind) {
    // The id of this server's upload the reference names, or "" for any other reference.
    const auto upload_id = [&]() -> std::string {
      std::vector<std::string> prefixes = {"upload:", "/files/"};
      if (!base.empty()) prefixes.push_back(base + "/files/");
      for (const std::string& prefix : prefixes) {
        if (reference.rfind(prefix, 0) == 0) return reference.substr(prefix.size());
      }
      return "";
    };
    const std::string id = upload_id();
    if (id.empty()) {
      const std::string inline_form = kind == "mesh"       ? "\"data_base64\" with \"format\""
                                      : kind == "scenario" ? "the scenario object"
                                                           : "\"text\"";
      throw InputError("", "",
                       "the service reads no files of its own and fetches none: send the " + std::string(kind) +
                           " inline (" + inline_form + ") or upload it (POST /files) and name it \"upload:ID\" or "
                           "\"/files/ID\"");
    }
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
