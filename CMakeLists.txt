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
    -Wcast-align -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion -Wformat=2
    # GCC 12 reports false maybe-uninitialized positives inside nlohmann::json iterators.
    -Wno-maybe-uninitialized)
if(COMUROS_WERROR)
  list(APPEND COMUROS_WARNINGS -Werror)
endif()
if(COMUROS_SANITIZE)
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
