# Tests mirror the renderer's parts (model, assets, pipeline, measure) and the front ends (app);
# the stage tests reach the pipeline's internal headers on purpose.
find_package(GTest REQUIRED)

add_executable(renderer_tests
  model/math_test.cpp
  model/color_test.cpp
  model/mesh_shapes_test.cpp
  assets/mesh_obj_test.cpp
  assets/mesh_openmesh_test.cpp
  assets/mesh_normals_test.cpp
  assets/mesh_lod_test.cpp
  assets/mesh_gltf_test.cpp
  assets/scene_io_test.cpp
  assets/file_io_test.cpp
  assets/real_models_test.cpp
  pipeline/texture_test.cpp
  pipeline/shading_test.cpp
  pipeline/vertex_stage_test.cpp
  pipeline/primitive_setup_test.cpp
  pipeline/rasterizer_test.cpp
  pipeline/render_test.cpp
  pipeline/thread_pool_test.cpp
  pipeline/point_cloud_test.cpp
  pipeline/builtin_scene_test.cpp
  pipeline/inspect_test.cpp
  measure/image_metrics_test.cpp
  measure/accuracy_test.cpp
  measure/ladder_plot_test.cpp
)
target_include_directories(renderer_tests PRIVATE ${CMAKE_SOURCE_DIR}/renderer/src ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(renderer_tests PRIVATE
  STONE_ASSETS="${CMAKE_SOURCE_DIR}/assets")
target_link_libraries(renderer_tests PRIVATE stone_assets stone_measure stone_warnings GTest::gtest_main)
gtest_discover_tests(renderer_tests DISCOVERY_TIMEOUT 60)

add_executable(cli_tests app/cli_test.cpp app/presets_test.cpp)
target_include_directories(cli_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/app/common)
target_compile_definitions(cli_tests PRIVATE
  STONE_CLI="$<TARGET_FILE:stonelab-cli>"
  STONE_GEN="$<TARGET_FILE:stone-circle-gen>"
  STONE_CMAKE="${CMAKE_COMMAND}"
  STONE_BUILD_DIR="${CMAKE_BINARY_DIR}"
  STONE_ASSETS="${CMAKE_SOURCE_DIR}/assets")
target_link_libraries(cli_tests PRIVATE stone_assets stone_measure stone_warnings GTest::gtest_main)
add_dependencies(cli_tests stonelab-cli stone-circle-gen)
gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60)

if(STONE_BUILD_LAB)
  # The lab's parts that need no window.
  add_executable(lab_tests app/orbit_camera_test.cpp)
  target_link_libraries(lab_tests PRIVATE lab_core stone_warnings GTest::gtest_main)
  gtest_discover_tests(lab_tests DISCOVERY_TIMEOUT 60)

  # The lab under its own Xvfb (each test process starts one), driven by xdotool.
  add_executable(lab_gui_tests app/lab_gui_test.cpp)
  target_include_directories(lab_gui_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(lab_gui_tests PRIVATE STONE_LAB="$<TARGET_FILE:stonelab>")
  target_link_libraries(lab_gui_tests PRIVATE stone_assets stone_measure stone_warnings nlohmann_json::nlohmann_json
                                              GTest::gtest_main)
  add_dependencies(lab_gui_tests stonelab)
  gtest_discover_tests(lab_gui_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gui TIMEOUT 180 RESOURCE_LOCK xvfb)

  # The GPU view against the CPU renderer, under an Xvfb of the test process's own.
  add_executable(gl_tests app/gl_test.cpp)
  target_include_directories(gl_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(gl_tests PRIVATE STONE_CLI="$<TARGET_FILE:stonelab-cli>")
  target_link_libraries(gl_tests PRIVATE stone_gl stone_assets stone_measure stone_warnings GTest::gtest_main)
  add_dependencies(gl_tests stonelab-cli)
  gtest_discover_tests(gl_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gui TIMEOUT 180 RESOURCE_LOCK xvfb)
endif()

# 10,000 frames with every parameter random, extremes included: no NaN, memory flat after warm-up.
# (AddressSanitizer's quarantine holds freed memory, so its build skips the memory check.)
if(STONE_SANITIZE)  # the sanitizers' own bookkeeping grows the resident set
  set(SOAK_MEMORY_CHECK --no-memory-check)
endif()
add_test(NAME Soak.TenThousandRandomFrames
         COMMAND stonelab-cli soak --frames 10000 --size 160x120 --seed 1 ${SOAK_MEMORY_CHECK})
set_tests_properties(Soak.TenThousandRandomFrames PROPERTIES LABELS soak TIMEOUT 600)

# The four parts' includes follow their arrows (model <- assets, pipeline <- measure).
add_test(NAME Architecture.IncludesRunAlongTheArrows
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/layers.cmake)
