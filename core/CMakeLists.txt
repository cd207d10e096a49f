# core: the allocation-free control part that the firmware links (kickscope_core_control: built without
# exceptions or RTTI; src/control/), and units, field geometry, world/referee types, text formatting and strict
# JSON reading (kickscope_core).
file(GLOB KICKSCOPE_CORE_CONTROL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/control/*.cpp)
add_library(kickscope_core_control STATIC ${KICKSCOPE_CORE_CONTROL_SOURCES})
target_include_directories(kickscope_core_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(kickscope_core_control PRIVATE -fno-exceptions -fno-rtti)
target_link_libraries(kickscope_core_control PUBLIC Eigen3::Eigen)
kickscope_warnings(kickscope_core_control)

file(GLOB KICKSCOPE_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(kickscope_core STATIC ${KICKSCOPE_CORE_SOURCES})
target_include_directories(kickscope_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(kickscope_core PUBLIC kickscope_core_control Eigen3::Eigen nlohmann_json::nlohmann_json)
kickscope_warnings(kickscope_core)
