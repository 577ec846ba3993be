#pragma once
// The operations of the API as data (the route table holds one per method and path) and the
// OpenAPI 3.0 document made from them: every operation with its status codes and their schemas
// (application/json, application/problem+json), its parameters (path, query, the Prefer header)
// and the headers it answers with. The schemas follow OGC API - Processes 1.0 (statusInfo,
// jobList, process, processList, results, exception, landingPage, confClasses, link).

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace umbra::serve {

struct ResponseDoc {
  unsigned status = 200;
  std::string description;
  /// What the body is: a schema of components/schemas ("statusInfo", ...), "exception"
  /// (application/problem+json), "openapi", "events" (text/event-stream), "output" (any media
  /// type: a raw output or a file), "execution" (sync: a raw output or a results document), or
  /// "" (no body).
  std::string body;
  std::vector<std::string> headers;  ///< response headers of components/headers ("Location", ...)
};

struct OperationDoc {
  std::string method;  ///< upper case, as on the wire: GET, POST, DELETE
  std::string summary;
  std::vector<std::string> parameters;  ///< of components/parameters: "limit", "Prefer", "name", ...
  std::string request_body;             ///< "" none, "execute" (JSON), "file" (bytes)
  std::vector<ResponseDoc> responses;
};

struct PathDoc {
  std::string pattern;  ///< "/jobs/{jobID}"
  std::vector<OperationDoc> operations;
};

/// The document. Every GET operation is also given as HEAD (its responses without bodies), every
/// path an OPTIONS (204 with Allow). `bearer`: every operation needs the token (401 otherwise).
nlohmann::json openapi_document(const std::vector<PathDoc>& paths, bool bearer);

/// The components/schemas alone (the tests and the process descriptions name them).
const nlohmann::json& ogc_schemas();

}  // namespace umbra::serve
