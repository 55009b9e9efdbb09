# Tests mirror renderer/src; the stage tests reach the renderer's internal headers on purpose.
find_package(GTest REQUIRED)

add_executable(renderer_tests
  math_test.cpp
  color_test.cpp
  texture_test.cpp
  mesh_shapes_test.cpp
  mesh_obj_test.cpp
  mesh_openmesh_test.cpp
  mesh_normals_test.cpp
  scene_io_test.cpp
  file_io_test.cpp
  shading_test.cpp
  vertex_stage_test.cpp
  primitive_setup_test.cpp
  rasterizer_test.cpp
  render_test.cpp
  image_metrics_test.cpp
  accuracy_test.cpp
  thread_pool_test.cpp
  real_models_test.cpp
  mesh_gltf_test.cpp
  point_cloud_test.cpp
  builtin_scene_test.cpp
  inspect_test.cpp
)
target_include_directories(renderer_tests PRIVATE ${CMAKE_SOURCE_DIR}/renderer/src ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(renderer_tests PRIVATE
  STONE_ASSETS="${CMAKE_SOURCE_DIR}/assets")
target_link_libraries(renderer_tests PRIVATE renderer stone_warnings GTest::gtest_main)
gtest_discover_tests(renderer_tests DISCOVERY_TIMEOUT 60)

add_executable(cli_tests cli_test.cpp)
target_compile_definitions(cli_tests PRIVATE
  STONE_CLI="$<TARGET_FILE:stonelab-cli>"
  STONE_GEN="$<TARGET_FILE:stone-circle-gen>"
  STONE_CMAKE="${CMAKE_COMMAND}"
  STONE_BUILD_DIR="${CMAKE_BINARY_DIR}"
  STONE_ASSETS="${CMAKE_SOURCE_DIR}/assets")
target_link_libraries(cli_tests PRIVATE renderer stone_warnings GTest::gtest_main)
add_dependencies(cli_tests stonelab-cli stone-circle-gen)
gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60)

if(STONE_BUILD_LAB)
  # The lab's parts that need no window.
  add_executable(lab_tests orbit_camera_test.cpp)
  target_link_libraries(lab_tests PRIVATE lab_core stone_warnings GTest::gtest_main)
  gtest_discover_tests(lab_tests DISCOVERY_TIMEOUT 60)

  # The lab under its own Xvfb (each test process starts one), driven by xdotool.
  add_executable(lab_gui_tests lab_gui_test.cpp)
  target_compile_definitions(lab_gui_tests PRIVATE STONE_LAB="$<TARGET_FILE:stonelab>")
  target_link_libraries(lab_gui_tests PRIVATE renderer stone_warnings nlohmann_json::nlohmann_json
                                              GTest::gtest_main)
  add_dependencies(lab_gui_tests stonelab)
  gtest_discover_tests(lab_gui_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gui TIMEOUT 180 RESOURCE_LOCK xvfb)
endif()

# 10,000 frames with every parameter random, extremes included: no NaN, memory flat after warm-up.
# (AddressSanitizer's quarantine holds freed memory, so its build skips the memory check.)
if(STONE_SANITIZE)  # the sanitizers' own bookkeeping grows the resident set
  set(SOAK_MEMORY_CHECK --no-memory-check)
endif()
add_test(NAME Soak.TenThousandRandomFrames
         COMMAND stonelab-cli soak --frames 10000 --size 160x120 --seed 1 ${SOAK_MEMORY_CHECK})
set_tests_properties(Soak.TenThousandRandomFrames PROPERTIES LABELS soak TIMEOUT 600)
