# reports: PNG figures (OpenCV drawing, libpng/TurboJPEG files), the offline HTML match report and table export,
# read from the match database by SQL (through the analyzer's schema and SQLite wrapper).
kickscope_library(kickscope_reports reports DEPS kickscope_core OpenCV::core OpenCV::imgproc)
target_link_libraries(kickscope_reports PRIVATE kickscope_analyzer nlohmann_json::nlohmann_json PNG::PNG
                                                TurboJPEG::TurboJPEG)
