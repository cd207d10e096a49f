# firmware: the robot control loop and the team AI, written for a microcontroller (no heap, no exceptions, no RTTI).
kickscope_library(kickscope_firmware firmware DEPS kickscope_core_control)
target_compile_options(kickscope_firmware PRIVATE -fno-exceptions -fno-rtti)
