# Training: samples (no torch), and the libtorch network, trainer and cascade.
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
add_library(radcam_train src/sample.cc)
add_library(radcam::train ALIAS radcam_train)
target_include_directories(radcam_train PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(radcam_train PUBLIC radcam::core PRIVATE opencv_imgproc radcam_warnings)
