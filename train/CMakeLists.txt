# Training: samples (no torch), the libtorch network, trainer and cascade.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(radcam_train src/cascade.cc src/model.cc src/network.cc src/sample.cc src/trainer.cc)
add_library(radcam::train ALIAS radcam_train)
target_include_directories(radcam_train PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# Torch is in the public headers of train/ (network.h), so it is PUBLIC here, and only here and
# in eval/.
target_link_libraries(radcam_train PUBLIC radcam::core ${TORCH_LIBRARIES} PRIVATE opencv_imgproc opencv_imgcodecs
  radcam_warnings)
# torch/torch.h costs ~20 s per translation unit on two cores: compile it once.
target_precompile_headers(radcam_train PRIVATE <torch/torch.h>)
