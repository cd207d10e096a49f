# analyzer: tracking, match events (kicks, possession, passes, shots, goals, attack starts, offside) and the
# SQLite match database. Never includes importers headers.
kickscope_library(kickscope_analyzer analyzer DEPS kickscope_core SQLite::SQLite3)
target_link_libraries(kickscope_analyzer PRIVATE OpenSSL::Crypto nlohmann_json::nlohmann_json)
kickscope_pgo(kickscope_analyzer)
