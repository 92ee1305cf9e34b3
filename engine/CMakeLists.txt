formica_library(formica_engine RECURSE DEPS nlohmann_json::nlohmann_json)
