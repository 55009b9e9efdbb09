cmake_minimum_required(VERSION 3.25)
project(RasterSurfaceStone VERSION 0.4.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

set(STONE_SANITIZE "" CACHE STRING
    "Sanitizer build: address (ASan + UBSan) or thread (TSan); empty for none")
option(STONE_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; implies ASan + UBSan)" OFF)
option(STONE_BUILD_LAB "Build the GLFW + ImGui lab window" ON)

# ---- Interface targets: warnings and sanitizers ------------------------------------------------
add_library(stone_warnings INTERFACE)
# -Wno-psabi: GCC and Clang note that 32-byte vector values (the shading packets' Lanes) are
# passed differently with and without AVX; they only pass between functions of one build.
target_compile_options(stone_warnings INTERFACE -Wall -Wextra -Wno-psabi)

add_library(stone_sanitizers INTERFACE)
if(STONE_FUZZ)
  # Coverage instrumentation for everything the fuzz targets link; they add -fsanitize=fuzzer.
  target_compile_options(stone_sanitizers INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                                                    -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(stone_sanitizers INTERFACE -fsanitize=address,undefined)
elseif(NOT STONE_SANITIZE)
  # no sanitizer (empty or OFF)
elseif(STONE_SANITIZE STREQUAL "address")
  target_compile_options(stone_sanitizers INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                    -fno-sanitize-recover=undefined)
  target_link_options(stone_sanitizers INTERFACE -fsanitize=address,undefined)
elseif(STONE_SANITIZE STREQUAL "thread")
  target_compile_options(stone_sanitizers INTERFACE -fsanitize=thread)
  target_link_options(stone_sanitizers INTERFACE -fsanitize=thread)
else()
  message(FATAL_ERROR "STONE_SANITIZE must be address, thread or empty (got '${STONE_SANITIZE}')")
endif()

# ---- External packages (Debian 12) -------------------------------------------------------------
find_package(glm REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
find_package(Threads REQUIRED)

# ---- The renderer: model, assets, pipeline, measure (renderer/CMakeLists.txt) ---------------
add_subdirectory(renderer)

# ---- Front ends --------------------------------------------------------------------------------
# The GPU view: the scene through OpenGL 3.3, for the lab and the CLI's --gl.
find_package(glfw3 REQUIRED)
find_package(OpenGL REQUIRED)
add_library(stone_gl STATIC app/gl/gl_context.cpp app/gl/gl_renderer.cpp)
target_include_directories(stone_gl PUBLIC app/gl)
target_link_libraries(stone_gl PUBLIC stone_pipeline PRIVATE stone_warnings glfw OpenGL::GL)

add_executable(stonelab-cli app/cli/main.cpp app/cli/accuracy.cpp app/cli/bench_suite.cpp
                            app/cli/host.cpp app/cli/soak.cpp)
target_include_directories(stonelab-cli PRIVATE app/common)
target_compile_definitions(stonelab-cli PRIVATE STONE_VERSION="${PROJECT_VERSION}")
target_link_libraries(stonelab-cli PRIVATE stone_assets stone_measure stone_gl stone_warnings CLI11::CLI11
                                           nlohmann_json::nlohmann_json PkgConfig::STB)

add_executable(stone-circle-gen app/gen/stone_circle_gen.cpp)
target_link_libraries(stone-circle-gen PRIVATE stone_assets stone_warnings)

if(STONE_BUILD_LAB)
  add_subdirectory(third_party)
  # The window-free parts (camera, render thread, async loading, accuracy measurement) are a
  # library the tests use.
  add_library(lab_core STATIC
    app/lab/orbit_camera.cpp
    app/lab/render_worker.cpp
    app/lab/async_load.cpp
    app/lab/accuracy_job.cpp)
  target_include_directories(lab_core PUBLIC app/lab PRIVATE app/common)
  target_link_libraries(lab_core PUBLIC stone_assets stone_measure PRIVATE stone_warnings)

  add_executable(stonelab
    app/lab/main.cpp
    app/lab/lab.cpp
    app/lab/panel.cpp
    app/lab/file_dialog.cpp
    app/lab/view_texture.cpp)
  target_include_directories(stonelab PRIVATE app/common)
  target_compile_definitions(stonelab PRIVATE STONE_VERSION="${PROJECT_VERSION}")
  target_link_libraries(stonelab PRIVATE lab_core stone_gl stone_warnings CLI11::CLI11 imgui_glfw_gl3
                                         nlohmann_json::nlohmann_json)
endif()

# ---- Install: cmake --install build [--prefix DIR] -------------------------------------------
# The binaries find the assets beside themselves (stone::asset_dir), so the tree runs from
# anywhere.
install(TARGETS stonelab-cli stone-circle-gen RUNTIME DESTINATION bin)
if(STONE_BUILD_LAB)
  install(TARGETS stonelab RUNTIME DESTINATION bin)
endif()
install(DIRECTORY assets/ DESTINATION share/raster-surface-stone/assets)
install(FILES LICENSE README.md DESTINATION share/doc/raster-surface-stone)

# ---- Tests -------------------------------------------------------------------------------------
enable_testing()
if(STONE_FUZZ)
  add_subdirectory(tests/fuzz)
else()
  add_subdirectory(tests)
endif()
