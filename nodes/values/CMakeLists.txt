# The domain value types the stages exchange beyond the engine's own (mesh,
# float map, image, video, glTF file, face model, bilinear model, face frame):
# their serialization, hashing and export. A shared library of its own, so a
# plugin that takes or gives these values links it, not the adapters.
add_library(furrow_values SHARED
  value_types.cpp mesh.cpp mesh_properties.cpp float_map.cpp exr_file.cpp image.cpp video.cpp gltf_file.cpp
  face_model_value.cpp bilinear_value.cpp face_frame_value.cpp)
target_link_libraries(furrow_values PUBLIC furrow_graph furrow_geometry
  PRIVATE furrow_mesh_io furrow_face_model furrow_bilinear furrow_capture furrow_image_codec OpenEXR::OpenEXR fmt::fmt)
target_link_options(furrow_values PRIVATE -Wl,--no-undefined)
