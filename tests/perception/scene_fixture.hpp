#pragma once
// A small simulated work cell shared by the perception tests.
#include "perception/scene/sim_scene.hpp"
#include "test_meshes.hpp"

namespace ius::perception::testing {

inline const Eigen::Vector3d kPhantomCentre(0.5, 0.0, 0.0);
inline constexpr double kCapRadius = 0.08, kCapHeight = 0.04;

inline board::Markers testMarkers() {
  board::Markers markers;
  markers.dictionary = "DICT_4X4_50";
  markers.size_m = 0.04;
  markers.ids = {0, 1, 2, 3};
  return markers;
}

inline SceneConfig testSceneConfig(int rings = 30, int segments = 60) {
  return defaultSceneConfig(testMarkers(),
                            sphericalCap(kPhantomCentre, kCapRadius, kCapHeight, rings, segments),
                            kPhantomCentre, 0.11);
}

inline Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitY());
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitX();
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = x;
  pose.linear().col(1) = y;
  pose.linear().col(2) = z;
  pose.translation() = eye;
  return pose;
}

}  // namespace ius::perception::testing
