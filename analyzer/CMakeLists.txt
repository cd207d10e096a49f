# analyzer: tracking, match events (kicks, possession, passes, shots, goals, attack starts, offside) and the
# SQLite match database (its schema, and the project's one SQLite wrapper). Never includes importers headers.
kickscope_library(kickscope_analyzer analyzer DEPS kickscope_core kickscope_platform)
target_link_libraries(kickscope_analyzer PRIVATE SQLite::SQLite3 OpenSSL::Crypto nlohmann_json::nlohmann_json)
kickscope_pgo(kickscope_analyzer)
# The latency search's spectra (velocity.cpp): complex products without the C99 recovery of infinite and NaN
# results (its test and branch on every product cost about a tenth of Eigen's FFT). Every value there is finite,
# and a product of finite values is the same with either rule. At -O3 (the FFT and the grid loops: about 3 % less
# CPU for the velocity analysis; no option that reorders or contracts floating-point operations, so every value is
# the same). The file is compiled outside the unity batches.
set_source_files_properties(src/velocity.cpp PROPERTIES COMPILE_OPTIONS "-fcx-limited-range;-O3"
                                                        SKIP_UNITY_BUILD_INCLUSION ON)
