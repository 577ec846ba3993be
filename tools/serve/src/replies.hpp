#pragma once
// The replies the routes share: JSON documents and the OGC exception types.

#include "http_server.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

namespace umbra::serve {

inline constexpr const char* kOgcRel = "http://www.opengis.net/def/rel/ogc/1.0/";
inline constexpr const char* kOgcProblem = "http://www.opengis.net/def/exceptions/ogcapi-processes-1/1.0/";

/// `j` as the body (invalid UTF-8 replaced: a document is always written).
Reply json_reply(const nlohmann::json& j, unsigned status = 200);
Reply not_found(const std::string& detail);
Reply invalid_input(const std::string& detail);
Reply no_such_job(const std::string& id);
/// 503 with Retry-After: the queue (--max-queue) is full, or the server is stopping.
Reply busy(bool stopping, int max_queue);
/// 507: what it would take is more than --max-data-gb leaves.
Reply insufficient_storage(const std::string& detail);

/// The media type of a file the server writes, from its extension.
std::string content_type_of(const std::filesystem::path& file);

}  // namespace umbra::serve
