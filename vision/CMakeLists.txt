# Local vision (a robot's own camera): rendering camera frames, the HSV beacon pipeline, wall detection into a
# pseudo laser scan, and localisation against a known map. OpenCV core/imgproc, Eigen.
kickscope_library(kickscope_vision vision DEPS kickscope_core OpenCV::core OpenCV::imgproc)
