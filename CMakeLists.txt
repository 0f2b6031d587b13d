cmake_minimum_required(VERSION 3.22)
project(comuros VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(COMUROS_WERROR "Treat warnings as errors" OFF)
option(COMUROS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(COMUROS_BUILD_TESTS "Build the test suite" ON)
# libFuzzer targets (tests/fuzz): needs clang (CC=clang CXX=clang++); builds only
# the libraries the fuzz targets need, instrumented for coverage + ASan/UBSan.
option(COMUROS_FUZZ "Build the libFuzzer targets only (clang)" OFF)

# ccache, when installed, makes rebuilds in several build trees cheap.
find_program(COMUROS_CCACHE ccache)
if(COMUROS_CCACHE)
  set(CMAKE_C_COMPILER_LAUNCHER ${COMUROS_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${COMUROS_CCACHE})
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# Warnings apply to project code only; generated DDS code gets its own flags.
set(COMUROS_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
    -Wcast-align -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion -Wformat=2)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 reports false maybe-uninitialized positives inside nlohmann::json iterators.
  list(APPEND COMUROS_WARNINGS -Wno-maybe-uninitialized)
endif()
if(COMUROS_WERROR)
  list(APPEND COMUROS_WARNINGS -Werror)
endif()
if(COMUROS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "COMUROS_FUZZ needs clang: configure with CC=clang CXX=clang++ (see docs/reliability.md)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
elseif(COMUROS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Where executables find scenarios/ and robots/ data unless COMUROS_HOME says otherwise.
set(COMUROS_DEFAULT_HOME "${CMAKE_SOURCE_DIR}")

find_package(Threads REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(CycloneDDS REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(JPEG REQUIRED)  # libjpeg-turbo and libpng: robots/perception/image_files.h
find_package(PNG REQUIRED)
find_package(CURL REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Protobuf REQUIRED)
find_package(spdlog REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LUA REQUIRED IMPORTED_TARGET lua5.4)
find_program(FASTDDSGEN fastddsgen REQUIRED)

# comuros_target_defaults(target): project warnings and include layout.
function(comuros_target_defaults target)
  target_compile_options(${target} PRIVATE ${COMUROS_WARNINGS})
endfunction()

add_subdirectory(idl)
add_subdirectory(common)
if(COMUROS_FUZZ)
  # Only what the fuzz targets link: the task manager's plan reading and
  # checking, the robot agent's program checks (and their dependencies).
  add_subdirectory(services/task_manager)
  add_subdirectory(robots/agent)
  add_subdirectory(tests/fuzz)
  return()
endif()
add_subdirectory(services)
add_subdirectory(robots)
add_subdirectory(tools/evaluation)
add_subdirectory(tools/launch)
add_subdirectory(tools/bench)
add_subdirectory(tools/record)
add_subdirectory(tools/comuros)
add_subdirectory(tools/topic)

if(COMUROS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
