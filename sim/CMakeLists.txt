# sim: the deterministic 2D match simulator (physics, referee, vision, logging, ground truth).
kickscope_library(kickscope_sim sim DEPS kickscope_core kickscope_firmware kickscope_importers)
target_link_libraries(kickscope_sim PRIVATE nlohmann_json::nlohmann_json)
