# farsight::spatial - small frame and pose helpers shared by services' adapters
# (pose at a stamp); Eigen only.
farsight_add_library(spatial INTERFACE PUBLIC_DEPS Eigen3::Eigen)
