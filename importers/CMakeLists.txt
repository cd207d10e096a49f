# importers: file formats -> core types. The only folder that sees generated protobuf headers.
# The .proto files import each other by bare file name, so protoc runs with proto/ as its only import root.
file(GLOB proto_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/proto/*.proto)
set(proto_out ${CMAKE_CURRENT_BINARY_DIR}/pb)
file(MAKE_DIRECTORY ${proto_out})
set(proto_srcs)
foreach(proto ${proto_files})
  get_filename_component(stem ${proto} NAME_WE)
  list(APPEND proto_srcs ${proto_out}/${stem}.pb.cc)
  add_custom_command(
    OUTPUT ${proto_out}/${stem}.pb.cc ${proto_out}/${stem}.pb.h
    COMMAND protobuf::protoc --proto_path=${CMAKE_CURRENT_SOURCE_DIR}/proto --cpp_out=${proto_out} ${proto}
    DEPENDS ${proto_files} protobuf::protoc
    COMMENT "protoc ${stem}.proto"
    VERBATIM)
endforeach()
add_library(kickscope_proto STATIC ${proto_srcs})
target_link_libraries(kickscope_proto PUBLIC protobuf::libprotobuf ZLIB::ZLIB)
target_include_directories(kickscope_proto PUBLIC ${proto_out})

kickscope_library(kickscope_importers importers DEPS kickscope_core kickscope_platform)
target_link_libraries(kickscope_importers PRIVATE kickscope_proto ZLIB::ZLIB isal csv nlohmann_json::nlohmann_json)
kickscope_pgo(kickscope_proto)
kickscope_pgo(kickscope_importers)
