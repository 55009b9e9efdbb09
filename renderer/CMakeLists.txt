# The renderer in four parts, each a static library. The arrows run one way: assets, pipeline and
# measure use model; measure uses pipeline; only the front ends use assets
# (tests/layers.cmake checks the includes).

# Shared by the parts: sqrt inlines instead of calling libm to set errno, and comparisons may be
# evaluated on every lane (no floating-point traps): both let the per-lane loops vectorise. Nothing
# reads errno or traps.
function(stone_part name)
  add_library(${name} STATIC ${ARGN})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_compile_options(${name} PRIVATE -fno-math-errno -fno-trapping-math)
  target_link_libraries(${name} PUBLIC stone_sanitizers PRIVATE stone_warnings)
endfunction()

# ---- model: the plain data every part shares ---------------------------------------------------
stone_part(stone_model
  src/model/color.cpp
  src/model/mesh.cpp
  src/model/mesh_shapes.cpp
  src/model/texture.cpp
  src/model/scene.cpp)
target_link_libraries(stone_model PUBLIC glm::glm)

# ---- assets: files in and out (the only part that reads OpenMesh, stb, JSON and glTF) ----------
stone_part(stone_assets
  src/assets/file_io.cpp
  src/assets/image_io.cpp
  src/assets/polygon.cpp
  src/assets/mesh_normals.cpp
  src/assets/mesh_obj.cpp
  src/assets/mesh_polygons.cpp
  src/assets/mesh_off.cpp
  src/assets/mesh_openmesh.cpp
  src/assets/mesh_gltf.cpp
  src/assets/ply_check.cpp
  src/assets/mesh_io.cpp
  src/assets/mesh_lod.cpp
  src/assets/scene_io.cpp)
target_compile_definitions(stone_assets PRIVATE STONE_ASSET_DIR="${CMAKE_SOURCE_DIR}/assets")
target_link_libraries(stone_assets
  PUBLIC stone_model
  PRIVATE OpenMeshCore OpenMeshTools nlohmann_json::nlohmann_json PkgConfig::STB TinyGLTF::TinyGLTF)

# ---- pipeline: vertex -> setup -> raster/pixel/merge -> stars -> resolve -----------------------
stone_part(stone_pipeline
  src/pipeline/shading.cpp
  src/pipeline/texture_sampling.cpp
  src/pipeline/thread_pool.cpp
  src/pipeline/framebuffer.cpp
  src/pipeline/vertex_stage.cpp
  src/pipeline/primitive_setup.cpp
  src/pipeline/rasterizer.cpp
  src/pipeline/pixel_stage.cpp
  src/pipeline/inspect.cpp
  src/pipeline/star_field.cpp
  src/pipeline/point_sprites.cpp
  src/pipeline/render.cpp
  src/pipeline/resolve.cpp)
# The vertex stage's lanes round as glm's scalar maths and primitive setup's scalar snapping do
# (see transform_vertices): no multiply-adds fused in its x86-64-v3 build.
set_source_files_properties(src/pipeline/vertex_stage.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_link_libraries(stone_pipeline PUBLIC stone_model Threads::Threads)

# ---- measure: the reference renderer, image metrics, FLIP, the accuracy ladder -----------------
stone_part(stone_measure
  src/measure/reference_render.cpp
  src/measure/image_metrics.cpp
  src/measure/flip.cpp
  src/measure/quality.cpp
  src/measure/accuracy.cpp
  src/measure/ladder_plot.cpp)
# The reference renderer takes the pipeline's coverage rule and clip planes from its internal header.
target_include_directories(stone_measure PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# stb_easy_font (header only) draws the plots' labels.
target_link_libraries(stone_measure PUBLIC stone_pipeline PRIVATE PkgConfig::STB)
