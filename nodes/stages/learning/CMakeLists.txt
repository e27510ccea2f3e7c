# The learning stages (paper section 5): the VAE with its losses and the WEN,
# trained and run with libtorch. libtorch stays inside this folder's .cpp
# files; the headers the rest of Furrow includes (vae_training.h, wen.h,
# map_set.h, training_hooks.h, vae_options.h) are plain.
add_library(furrow_learning STATIC
  vae_options.cpp vae_network.cpp adjoint_transposed_conv.cpp fused_adam.cpp map_source.cpp map_encoding.cpp map_losses.cpp map_tensors.cpp torch_state.cpp training_loop.cpp rank_group.cpp shared_memory_sum.cpp shared_batch_norm.cpp channel_sums.cpp bernoulli_rows.cpp whole_batch.cpp
  vae_training.cpp vae_inference.cpp wen.cpp evaluation.cpp principal_components.cpp input_novelty.cpp)
target_include_directories(furrow_learning PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(furrow_learning PUBLIC Eigen3::Eigen PRIVATE furrow_io ${TORCH_LIBRARIES} fmt::fmt ${CMAKE_DL_LIBS})
# Data-parallel training (rank_group.cpp): c10d's ProcessGroupGloo, declared
# only with USE_C10D_GLOO, on Gloo's library (libgloo-dev's headers).
find_library(GLOO_LIBRARY gloo REQUIRED)
target_compile_definitions(furrow_learning PRIVATE USE_C10D_GLOO)
target_link_libraries(furrow_learning PRIVATE ${GLOO_LIBRARY})
# The fused Adam step's loop vectorizes its square roots only when they need
# not set errno (the values are never negative).
set_source_files_properties(fused_adam.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
