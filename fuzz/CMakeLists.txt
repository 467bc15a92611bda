# One libFuzzer target per reader, and one for the JSON-RPC request parser (clang only). The fuzzers link a library of just the readers
# and what they use, instrumented for coverage, so `make fuzz` does not compile the rest of the
# project (CGAL's headers in particular) a second time.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "WS_BUILD_FUZZ needs clang (use the 'fuzz' preset)")
endif()
set(WS_SRC ${PROJECT_SOURCE_DIR}/src/wiresculpt)
file(GLOB WS_IO_SOURCES CONFIGURE_DEPENDS ${WS_SRC}/mesh/io*.cpp)
add_library(ws_io_fuzz STATIC ${WS_IO_SOURCES} ${WS_SRC}/mesh/tri_mesh.cpp
                              ${WS_SRC}/core/error.cpp ${WS_SRC}/core/progress.cpp
                              ${WS_SRC}/core/files.cpp ${WS_SRC}/pipeline/rpc_message.cpp)
target_include_directories(ws_io_fuzz PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_compile_options(ws_io_fuzz PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
target_link_libraries(ws_io_fuzz PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE TinyGLTF::TinyGLTF)

file(GLOB WS_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src ${WS_FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE ws_io_fuzz)
  list(APPEND WS_FUZZ_TARGETS ${name})
endforeach()
add_custom_target(fuzzers DEPENDS ${WS_FUZZ_TARGETS})
