# reports: PNG figures (OpenCV drawing, libpng/TurboJPEG files), the offline HTML match report and table export,
# read from the match database by SQL.
kickscope_library(kickscope_reports reports DEPS kickscope_core SQLite::SQLite3 OpenCV::core OpenCV::imgproc)
target_link_libraries(kickscope_reports PRIVATE nlohmann_json::nlohmann_json PNG::PNG TurboJPEG::TurboJPEG)
