include(GoogleTest)

# Helpers shared by the tests: exact geodesics (CGAL), model paths. CGAL stays in support/*.cpp.
file(GLOB WS_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(ws_test_support STATIC ${WS_TEST_SUPPORT})
target_include_directories(ws_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ws_test_support PUBLIC wiresculpt GTest::gtest PRIVATE CGAL::CGAL)
target_compile_definitions(ws_test_support PUBLIC
  WS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  WS_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  WS_CLI_PATH="$<TARGET_FILE:wiresculpt_cli>")

file(GLOB WS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(wiresculpt_tests ${WS_TEST_SOURCES})
target_link_libraries(wiresculpt_tests PRIVATE ws_test_support wiresculpt GTest::gtest_main
  nlohmann_json::nlohmann_json)
add_dependencies(wiresculpt_tests wiresculpt_cli)
gtest_discover_tests(wiresculpt_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# Python tests (pytest, Debian's python3-pytest and python3-jsonschema): `wiresculpt serve` driven
# as a process over pipes, and the Python engine client the Blender and Maya front ends ship.
# Debian's own interpreter is used, so that its packages are found whatever else is on PATH.
find_program(WS_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(WS_SYSTEM_PYTHON)
  add_test(NAME Python.ServeProtocol
           COMMAND ${WS_SYSTEM_PYTHON} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/python/test_serve_protocol.py)
  set_tests_properties(Python.ServeProtocol PROPERTIES
    ENVIRONMENT "WIRESCULPT_BIN=$<TARGET_FILE:wiresculpt_cli>" TIMEOUT 900)
  # The Maya plug-in without Maya (docs/maya.md): its core against the engine (the shared models in
  # a test of their own, so that ctest -j runs them beside the rest), and its Maya layer checked.
  foreach(part IN ITEMS "Core;test_core.py;not shared" "SharedModels;test_core.py;shared"
                        "Layer;test_layer.py;")
    list(GET part 0 name)
    list(GET part 1 file)
    list(GET part 2 filter)
    add_test(NAME Maya.${name}
             COMMAND ${WS_SYSTEM_PYTHON} -m pytest -q -p no:cacheprovider -k "${filter}"
                     ${CMAKE_CURRENT_SOURCE_DIR}/maya/${file})
    set_tests_properties(Maya.${name} PROPERTIES
      ENVIRONMENT "WIRESCULPT_BIN=$<TARGET_FILE:wiresculpt_cli>" TIMEOUT 900)
  endforeach()
  # The Blender add-on inside Blender (docs/blender.md): the zip built, installed into a temporary
  # user folder and driven by addon_test.py; skipped (77) where Blender is not installed.
  add_test(NAME Blender.Addon
           COMMAND ${WS_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/blender/run_blender.py
                   --engine $<TARGET_FILE:wiresculpt_cli> addon_test.py)
  set_tests_properties(Blender.Addon PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
  add_test(NAME Blender.Package
           COMMAND ${WS_SYSTEM_PYTHON} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/blender/test_package.py)
  set_tests_properties(Blender.Package PROPERTIES
    ENVIRONMENT "WIRESCULPT_BIN=$<TARGET_FILE:wiresculpt_cli>" TIMEOUT 300)
else()
  message(WARNING "no /usr/bin/python3: the Python tests are not run (scripts/install-deps.sh)")
endif()

# WireSculpt Studio (docs/studio.md). The action layer is tested without a window; the app itself
# by scripted sessions under Xvfb with Mesa's software OpenGL, whose screenshots are checked by
# apps/studio/tests/check_shots.py. Without xvfb-run (or without the GL packages) those are not run.
set(WS_STUDIO_TESTS ${PROJECT_SOURCE_DIR}/apps/studio/tests)
add_executable(studio_actions_tests ${WS_STUDIO_TESTS}/actions_test.cpp)
target_link_libraries(studio_actions_tests PRIVATE ws_studio_actions ws_test_support GTest::gtest_main)
gtest_discover_tests(studio_actions_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
find_program(WS_XVFB_RUN xvfb-run)
if(WS_STUDIO_BUILT AND WS_XVFB_RUN AND WS_SYSTEM_PYTHON)
  add_test(NAME Studio.ScriptedSessionSpot
           COMMAND ${WS_SYSTEM_PYTHON} ${WS_STUDIO_TESTS}/test_scripted.py
                   --studio $<TARGET_FILE:wiresculpt_studio> --model ${PROJECT_SOURCE_DIR}/data/models/spot.obj
                   --work ${CMAKE_CURRENT_BINARY_DIR}/studio-spot)
  add_test(NAME Studio.ScriptedSessionShared
           COMMAND ${WS_SYSTEM_PYTHON} ${WS_STUDIO_TESTS}/test_scripted.py
                   --studio $<TARGET_FILE:wiresculpt_studio> --shared penguin_3362v.obj
                   --work ${CMAKE_CURRENT_BINARY_DIR}/studio-shared)
  add_test(NAME Studio.ScriptFailures
           COMMAND ${WS_SYSTEM_PYTHON} ${WS_STUDIO_TESTS}/test_scripted.py
                   --studio $<TARGET_FILE:wiresculpt_studio> --model ${PROJECT_SOURCE_DIR}/data/models/spot.obj
                   --work ${CMAKE_CURRENT_BINARY_DIR}/studio-failures --failures)
  set_tests_properties(Studio.ScriptedSessionSpot Studio.ScriptedSessionShared Studio.ScriptFailures
                       PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77
                       ENVIRONMENT "LIBGL_ALWAYS_SOFTWARE=1;WS_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
elseif(NOT WS_XVFB_RUN)
  message(STATUS "xvfb-run not found (xvfb, xauth): the studio's scripted window tests are not run")
endif()
