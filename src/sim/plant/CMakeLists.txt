# Debian's libmujoco-dev exports /usr/include/libqhull_r (from libqhull-dev) as a usage
# requirement although MuJoCo's public headers never include qhull.
find_package(mujoco REQUIRED)
ius_add_library(ius_plant
  SOURCES analytic_tissue.cpp mesh_tissue.cpp winkler_contact.cpp sensor_noise.cpp
          plant.cpp
  PUBLIC_LIBS ius_board ius_model ius_surface ius_ft Eigen3::Eigen
  PRIVATE_LIBS mujoco::mujoco)
