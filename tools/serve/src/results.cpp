#include "results.hpp"

#include "atomic_file.hpp"
#include "replies.hpp"
#include "umbra/model/error.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>

namespace umbra::serve {

using nlohmann::json;

namespace {

std::string base64(std::string_view bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned n = static_cast<unsigned char>(bytes[i]) << 16 | static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[n >> 18];
    out += kAlphabet[(n >> 12) & 63];
    out += kAlphabet[(n >> 6) & 63];
    out += kAlphabet[n & 63];
  }
  if (i < bytes.size()) {
    unsigned n = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) n |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kAlphabet[n >> 18];
    out += kAlphabet[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(n >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

// The listing of a run's files: links with their paths as titles.
json files_listing(const ResultSource& source) {
  json links = json::array();
  for (const std::string& f : files_under(source.out_dir)) {
    links.push_back({{"href", source.results_url + "/" + f}, {"type", content_type_of(f)}, {"title", f}});
  }
  return links;
}

// An output's bytes (in memory or read from the job's file).
std::string output_bytes(const ResultSource& source, const OutputSpec& o) {
  if (source.instant) return source.instant->body;
  if (o.file.empty()) return files_listing(source).dump(2) + "\n";
  const auto bytes = read_whole_file(source.out_dir / o.file);
  if (!bytes) throw OutputError("output " + o.id + " cannot be read");
  return *bytes;
}

json by_value(const ResultSource& source, const OutputSpec& o) {
  std::string bytes = output_bytes(source, o);
  if (o.media_type == "application/json") return {{"value", json::parse(bytes)}, {"mediaType", o.media_type}};
  if (o.media_type.rfind("text/", 0) == 0) return {{"value", std::move(bytes)}, {"mediaType", o.media_type}};
  return {{"value", base64(bytes)}, {"mediaType", o.media_type}, {"encoding", "base64"}};
}

}  // namespace

std::vector<std::string> files_under(const std::filesystem::path& out_dir) {
  std::vector<std::string> files;
  std::error_code ec;
  for (auto it = std::filesystem::recursive_directory_iterator(out_dir, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    if (it->is_regular_file()) files.push_back(std::filesystem::relative(it->path(), out_dir).generic_string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

Reply results_reply(const ResultSource& source, const Delivery& delivery) {
  const auto spec = [&](const std::string& id) { return *find_output(source.process, id); };
  const bool all_references = std::all_of(delivery.outputs.begin(), delivery.outputs.end(),
                                          [](const auto& o) { return o.second == Transmission::reference; });
  if (!delivery.document && delivery.outputs.size() == 1 && !all_references) {
    const OutputSpec& o = spec(delivery.outputs.front().first);
    Reply r;
    r.content_type = o.media_type;
    if (source.instant) {
      r.body = std::move(source.instant->body);
    } else if (o.file.empty()) {
      r.body = output_bytes(source, o);
    } else {
      r.file = source.out_dir / o.file;  // streamed from disk
    }
    return r;
  }
  if (!delivery.document && all_references) {
    // Raw by reference: no body, a Link header per output.
    Reply r;
    r.status = 204;
    r.content_type.clear();
    for (const auto& [id, mode] : delivery.outputs) {
      const OutputSpec& o = spec(id);
      r.headers.emplace_back("Link", "<" + source.results_url + "/" + o.id + ">; rel=\"item\"; type=\"" +
                                         o.media_type + "\"; title=\"" + o.id + "\"");
    }
    return r;
  }
  // The document (also for raw with several outputs by value, which 1.0 would send as multipart:
  // no process of this server has such outputs).
  json doc = json::object();
  for (const auto& [id, mode] : delivery.outputs) {
    const OutputSpec& o = spec(id);
    doc[id] = mode == Transmission::value
                  ? by_value(source, o)
                  : json{{"href", source.results_url + "/" + o.id}, {"type", o.media_type}, {"title", o.title}};
  }
  return json_reply(doc);
}

std::optional<Reply> output_reply(const ResultSource& source, const std::string& name) {
  if (const OutputSpec* o = find_output(source.process, name)) {
    Reply r;
    r.content_type = o->media_type;
    if (o->file.empty()) {
      r.body = output_bytes(source, *o);
      return r;
    }
    if (!std::filesystem::exists(source.out_dir / o->file)) return std::nullopt;
    r.file = source.out_dir / o->file;
    return r;
  }
  const std::vector<std::string> files = files_under(source.out_dir);
  if (std::find(files.begin(), files.end(), name) == files.end()) return std::nullopt;
  Reply r;
  r.file = source.out_dir / name;
  r.content_type = content_type_of(name);
  return r;
}

}  // namespace umbra::serve
