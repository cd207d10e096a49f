# importers: file formats -> core types. The only folder that sees generated protobuf headers.
file(GLOB proto_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/proto/*.proto)
add_library(kickscope_proto STATIC ${proto_files})
target_link_libraries(kickscope_proto PUBLIC protobuf::libprotobuf)
target_include_directories(kickscope_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
protobuf_generate(TARGET kickscope_proto LANGUAGE cpp IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/proto
                  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})

kickscope_library(kickscope_importers importers DEPS kickscope_core)
target_link_libraries(kickscope_importers PRIVATE kickscope_proto ZLIB::ZLIB nlohmann_json::nlohmann_json)
