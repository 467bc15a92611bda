# Every third-party dependency of WireSculpt, in one place. All are Debian 12 packages
# (scripts/install-deps.sh installs them); nothing is downloaded at build time.
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CGAL 5.5 REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 2.0 REQUIRED)
# cairo has no CMake package on Debian: pkg-config it. Used for the printable PDF templates,
# whose text is set in DejaVu Sans (fonts-dejavu-core), found at run time through fontconfig.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_program(WS_FC_MATCH fc-match)
if(WS_FC_MATCH)
  execute_process(COMMAND ${WS_FC_MATCH} -f "%{family}" "DejaVu Sans" OUTPUT_VARIABLE WS_PDF_FONT)
  if(NOT WS_PDF_FONT MATCHES "DejaVu Sans")
    message(WARNING "fontconfig has no DejaVu Sans (fonts-dejavu-core): the PDF templates will use "
                    "'${WS_PDF_FONT}' instead")
  endif()
endif()

if(WS_USE_CHOLMOD)
  find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
  find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
  find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)
  add_library(ws_cholmod INTERFACE)
  target_include_directories(ws_cholmod SYSTEM INTERFACE ${CHOLMOD_INCLUDE_DIR})
  target_link_libraries(ws_cholmod INTERFACE ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY} ${CMAKE_DL_LIBS})
  target_compile_definitions(ws_cholmod INTERFACE WS_USE_CHOLMOD=1)
endif()

if(WS_BUILD_TESTS)
  find_package(GTest REQUIRED)
  # pdftotext (poppler-utils) checks that the PDF templates' text is searchable; without it that
  # test is skipped.
  find_program(WS_PDFTOTEXT pdftotext)
  if(NOT WS_PDFTOTEXT)
    message(STATUS "pdftotext not found (poppler-utils): the PDF text test will be skipped")
  endif()
endif()
if(WS_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
