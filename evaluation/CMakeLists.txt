# evaluation: runs the firmware, the analyzer and the vision code against stored controller runs, simulated
# experiments, logs and camera images, and measures them (the `regress`, `mcl`, `camera` and `vision` commands).
# It links what it runs: kickscope_sim itself links neither the analyzer nor the vision code.
kickscope_library(kickscope_evaluation evaluation DEPS kickscope_sim kickscope_vision)
target_link_libraries(kickscope_evaluation PRIVATE kickscope_analyzer kickscope_importers kickscope_reports
                                                   nlohmann_json::nlohmann_json)
