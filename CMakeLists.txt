cmake_minimum_required(VERSION 3.25)
project(inkgrid VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Comic-strip rendering after Peter Hall: a CPU ray tracer with a procedural slab grid")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(INKGRID_BUILD_TESTS "Build the Catch2 test suite" ON)
option(INKGRID_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang only; tools/fuzz.sh)" OFF)
option(INKGRID_WERROR "Fail the build on any warning in inkgrid's own code (.ci/run sets it)" OFF)
set(INKGRID_SANITIZE "" CACHE STRING
    "Sanitizers for every target, e.g. address,undefined (./inkgrid.sh test-asan)")

# Sanitizers apply to all our code and the header-only libraries compiled into it; the shared
# libraries (Embree, TBB, OpenImageIO) stay uninstrumented. Undefined behaviour stops the
# program instead of printing and going on, so that a test or a fuzzer fails on it.
if(INKGRID_SANITIZE)
  add_compile_options(-fsanitize=${INKGRID_SANITIZE} -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${INKGRID_SANITIZE})
  # Buffers made uninitialised (Image::uninitialised) start as NaN, so that a test reading a
  # pixel nothing wrote fails here; ASan does not see uninitialised reads.
  add_compile_definitions(INKGRID_POISON_UNINITIALISED)
  # Tricky: with the sanitizers' instrumentation GCC's flow analysis reports std::function inside
  # Catch2's std::regex as maybe uninitialised (a false positive); the normal build keeps it.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()
if(INKGRID_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "INKGRID_FUZZ needs clang (libFuzzer): configure with "
                        "-DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage instrumentation everywhere; only the harnesses link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# The instruction set our code is compiled for (Embree picks its own at run time either way).
# "native", the default, is the building machine's CPU: AVX2 where it has it (about 8 % faster on
# the bunny than x86-64-v2), but the binary may not run on an older CPU. "x86-64-v2" (SSE4.2)
# runs on every x86 CPU since about 2009; the plain x86-64 baseline has no SSE4.1, so every
# floor() in the hatch code would be a slow emulation.
# An empty value leaves the compiler's default.
set(INKGRID_ARCH "native" CACHE STRING
    "-march= for inkgrid's code: native (this machine), x86-64-v2 (portable), or empty")
if(INKGRID_ARCH)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=${INKGRID_ARCH} INKGRID_HAS_ARCH_${INKGRID_ARCH})
  if(INKGRID_HAS_ARCH_${INKGRID_ARCH})
    add_compile_options(-march=${INKGRID_ARCH})
    # The width of the vectors the packet loops are compiled to. A ray packet has 16 lanes: with
    # AVX-512 one 512-bit vector holds a whole packet's values, and the loops run in about half
    # the instructions (the ratio to raw Embree 5 to 8 % higher on a Zen 5 EPYC, alternating
    # builds in one run). Without it, 256 bits (8 lanes). Tricky: GCC's tuning for AMD's first
    # Zen cores (which split a 256-bit operation in two) keeps loops 4 lanes wide even with AVX2,
    # and it tunes every newer AMD core it has no name for as the latest it knows, so the width
    # is always given; 8 lanes are still about 3 % faster on the bunny on a first Zen.
    include(CheckCXXSourceCompiles)
    set(CMAKE_REQUIRED_FLAGS -march=${INKGRID_ARCH})
    check_cxx_source_compiles("#ifndef __AVX512F__\n#error no AVX-512\n#endif\nint main() {}"
                              INKGRID_ARCH_HAS_AVX512_${INKGRID_ARCH})
    unset(CMAKE_REQUIRED_FLAGS)
    if(INKGRID_ARCH_HAS_AVX512_${INKGRID_ARCH})
      set(vector_width 512)
    else()
      set(vector_width 256)
    endif()
    check_cxx_compiler_flag(-mprefer-vector-width=${vector_width} INKGRID_HAS_VECTOR_WIDTH)
    if(INKGRID_HAS_VECTOR_WIDTH)
      add_compile_options(-mprefer-vector-width=${vector_width})
    endif()
  else()
    message(WARNING "The compiler does not take -march=${INKGRID_ARCH}; using its default")
  endif()
endif()

# Neither changes a single result: inkgrid never reads errno after a math call nor traps on
# floating-point exceptions. Without them GCC keeps a branch around every sqrt (to set errno) and
# will not vectorise floor(), so the loops that shade a whole ray packet at once stay scalar.
add_compile_options(-fno-math-errno -fno-trapping-math)

# GCC's first instruction-scheduling pass (off by default on x86), made register-pressure aware:
# the lane loops of the hatch grid and the shading hold more vector values than AVX2 has
# registers, and ordered this way fewer of them spill to the stack (the bunny 2 to 3 % faster).
# Scheduling only reorders instructions, so no result changes.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-fschedule-insns -fsched-pressure)
endif()

# Warnings for our own targets only, through an INTERFACE target.
add_library(inkgrid_warnings INTERFACE)
target_compile_options(inkgrid_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(INKGRID_WERROR)
  target_compile_options(inkgrid_warnings INTERFACE -Werror)
endif()

find_package(glm REQUIRED)
find_package(embree 3 REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)

# Tricky: Debian's OpenImageIO target lists /usr/include/opencv4 as an include directory although
# nothing of OpenCV is needed; CMake refuses a missing include directory, so drop it.
foreach(prop INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
  get_target_property(dirs OpenImageIO::OpenImageIO ${prop})
  if(dirs)
    list(REMOVE_ITEM dirs "/usr/include/opencv4")
    set_target_properties(OpenImageIO::OpenImageIO PROPERTIES ${prop} "${dirs}")
  endif()
endforeach()
include(cmake/oiio_load_order.cmake)

add_subdirectory(hatch)
add_subdirectory(renderer)
add_subdirectory(io)
add_subdirectory(apps)

if(INKGRID_FUZZ)
  add_subdirectory(fuzz)
endif()

if(INKGRID_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
