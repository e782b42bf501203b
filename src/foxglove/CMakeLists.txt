# The Foxglove WebSocket protocol server (docs/foxglove.md): websocketpp on standalone asio (Debian's
# libwebsocketpp-dev + libasio-dev, header-only, no Boost), JSON by nlohmann-json3-dev. No DDS.
add_library(glassfuse_foxglove STATIC protocol.cpp send_queue.cpp server.cpp)
target_include_directories(glassfuse_foxglove PUBLIC "${PROJECT_SOURCE_DIR}/include")
target_include_directories(glassfuse_foxglove SYSTEM PRIVATE "${WEBSOCKETPP_INCLUDE_DIR}" "${ASIO_INCLUDE_DIR}")
# ASIO_STANDALONE: websocketpp on asio without Boost. The tests' client uses the same definitions.
target_compile_definitions(glassfuse_foxglove PRIVATE ASIO_STANDALONE _WEBSOCKETPP_CPP11_STL_)
target_link_libraries(glassfuse_foxglove PRIVATE nlohmann_json::nlohmann_json PUBLIC Threads::Threads)
glassfuse_strict(glassfuse_foxglove)
glassfuse_fuzz_coverage(glassfuse_foxglove)
