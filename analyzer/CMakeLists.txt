# analyzer: tracking, match events (kicks, possession, passes, shots, goals, attack starts, offside) and the
# SQLite match database (its schema, and the project's one SQLite wrapper). Never includes importers headers.
kickscope_library(kickscope_analyzer analyzer DEPS kickscope_core)
target_link_libraries(kickscope_analyzer PRIVATE SQLite::SQLite3 OpenSSL::Crypto nlohmann_json::nlohmann_json)
kickscope_pgo(kickscope_analyzer)
