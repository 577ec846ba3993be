# umbra_serve: `umbra serve`, the illumination service (HTTP/JSON in the shape of OGC API -
# Processes), a thin client of the run API and of umbra::output like the CLI (public: an
# Execution holds the render's RenderRequest). Boost.Beast and Asio
# from Debian's libboost-dev (1.74, headers only) stay private.
find_package(Boost 1.74 CONFIG REQUIRED)
find_package(Threads REQUIRED)
umbra_add_library(NAME serve
  SRCS src/serve.cpp src/service.cpp src/http_server.cpp src/execution.cpp src/job_store.cpp src/uploads.cpp
       src/atomic_file.cpp src/request_json.cpp src/text.cpp src/serve_options.cpp src/service_jobs.cpp src/job_registry.cpp src/data_quota.cpp
       src/replies.cpp src/processes.cpp src/results.cpp src/job_list.cpp src/openapi.cpp src/request_budget.cpp
       src/srp_table_process.cpp src/static_app.cpp src/app_scene.cpp
  DEPS umbra::scenario umbra::output
  PRIVATE_DEPS CLI11::CLI11 Boost::headers Threads::Threads TBB::tbb nlohmann_json::nlohmann_json)
