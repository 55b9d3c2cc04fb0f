# Training: samples (no torch), the libtorch network, trainer and cascade.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(radcam_train src/batch_norm_relu6.cc src/cascade.cc src/compute.cc src/options.cc src/model.cc
  src/model_card.cc src/feature_cache.cc src/network.cc src/process_group.cc src/sample.cc src/world.cc
  # The trainer, in its parts (docs/training.md): the sets, the batches, the RGB features, one
  # stage's epochs, its schedule, what distribution adds, the curves, and the cascade (trainer.cc).
  src/training_set.cc src/batches.cc src/rgb_features.cc src/stage_trainer.cc src/schedule.cc
  src/distributed.cc src/learning_curves.cc src/trainer.cc src/weights_archive.cc)
add_library(radcam::train ALIAS radcam_train)
target_include_directories(radcam_train PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# The shipped models (models/, docs/models.md); $RADCAM_MODELS overrides it at run time. A
# generated header, not a definition: the tests reuse this target's precompiled torch header,
# which a definition of its own would make unusable for them.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/generated/radcam_model_dir.h.tmp
  "#pragma once\n#define RADCAM_MODEL_DIR \"${PROJECT_SOURCE_DIR}/models\"\n")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/generated/radcam_model_dir.h.tmp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/radcam_model_dir.h COPYONLY)
target_include_directories(radcam_train PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# Torch is in the public headers of train/ (network.h), so it is PUBLIC here, and only here and
# in eval/.
target_link_libraries(radcam_train PUBLIC radcam::core ${TORCH_LIBRARIES} PRIVATE opencv_imgproc opencv_imgcodecs
  radcam_warnings)
# at::parallel_for is inline and runs serially in a translation unit built without OpenMP (the
# fused batch norm's kernels); libtorch itself is built with it.
find_package(OpenMP REQUIRED)
set_source_files_properties(src/batch_norm_relu6.cc PROPERTIES COMPILE_OPTIONS "${OpenMP_CXX_FLAGS}"
  SKIP_PRECOMPILE_HEADERS ON)
target_link_libraries(radcam_train PRIVATE ${OpenMP_CXX_LIBRARIES})
# torch/torch.h costs ~20 s per translation unit on two cores: compile it once. The files that do
# not use libtorch skip it (loading the precompiled header alone takes seconds).
target_precompile_headers(radcam_train PRIVATE <torch/torch.h>)
set_source_files_properties(src/cascade.cc src/compute.cc src/learning_curves.cc src/model_card.cc
  src/options.cc src/sample.cc src/weights_archive.cc src/world.cc PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
