file(GLOB WS_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/wiresculpt/*.cpp)
add_executable(wiresculpt_cli ${WS_CLI_SOURCES})
set_target_properties(wiresculpt_cli PROPERTIES OUTPUT_NAME wiresculpt)
target_compile_options(wiresculpt_cli PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(wiresculpt_cli PRIVATE wiresculpt CLI11::CLI11 nlohmann_json::nlohmann_json)

add_subdirectory(studio)
