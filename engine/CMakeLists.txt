formica_library(formica_engine DEPS nlohmann_json::nlohmann_json)
