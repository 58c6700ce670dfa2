// The Winkler soft-tissue contact, alone (against analytic surfaces) and inside the plant.
#include <cmath>

#include <catch2/catch.hpp>

#include "drivers/ft/tool_gravity.hpp"

#include "sim/plant/analytic_tissue.hpp"
#include "sim/plant/plant.hpp"
#include "sim/plant/winkler_contact.hpp"
#include "sim_test_board.hpp"
#include "support/alloc_counter.hpp"

using Eigen::Matrix3d;
using Eigen::Vector3d;
using ius::sim::ContactWrench;
using ius::sim::PlaneTissue;
using ius::sim::SphereTissue;
using ius::sim::WinklerContact;

namespace {

ius::board::TissueContact boardTissue() {
  return ius::sim::testing::simBoard().plant->tissue;
}

// Probe face pointing down (tcp z = -world z), its centre at height h above the plane z = 0.
Matrix3d faceDown() {
  return Eigen::AngleAxisd(M_PI, Vector3d::UnitX()).toRotationMatrix();
}

}  // namespace

TEST_CASE("Contact force rises linearly with penetration at the full-face stiffness") {
  const WinklerContact contact(boardTissue());
  CHECK(contact.fullFaceStiffness() == Approx(300.0));
  PlaneTissue plane(Vector3d::Zero(), Vector3d::UnitZ());
  for (double depth : {0.0005, 0.001, 0.002, 0.005, 0.01}) {
    const ContactWrench w = contact.compute(plane, faceDown(), Vector3d(0.1, -0.2, -depth),
                                            Vector3d::Zero(), Vector3d::Zero());
    CHECK(w.force.z() == Approx(300.0 * depth).epsilon(1e-12));
    CHECK(w.force.head<2>().norm() < 1e-12);
    CHECK(w.moment.norm() < 1e-12);
    CHECK(w.samples_in_contact == contact.sampleCount());
  }
  // Above the surface: nothing.
  const ContactWrench free =
      contact.compute(plane, faceDown(), Vector3d(0, 0, 0.001), Vector3d::Zero(), Vector3d::Zero());
  CHECK(free.force.norm() == 0.0);
  CHECK(free.samples_in_contact == 0);
}

TEST_CASE("A tilted face: force and moment converge to the continuous Winkler integral") {
  auto config = boardTissue();
  config.samples_length = 400;
  config.samples_width = 2;
  const WinklerContact contact(config);
  PlaneTissue plane(Vector3d::Zero(), Vector3d::UnitZ());
  // Tilt about the face's y axis so that depth varies along its length x: delta(x) = d0 - x sin a
  // (only part of the face touches).
  const double tilt = 0.05, d0 = 0.0005;
  const Matrix3d rotation =
      faceDown() * Eigen::AngleAxisd(tilt, Vector3d::UnitY()).toRotationMatrix();
  const ContactWrench w =
      contact.compute(plane, rotation, Vector3d(0, 0, -d0), Vector3d::Zero(), Vector3d::Zero());
  // Face x axis in the world, and the height of face point x: z(x) = -d0 + x * (x_axis . z).
  const double slope = rotation.col(0).z();
  const double L = config.face_length_m, W = config.face_width_m,
               k = config.winkler_modulus_n_per_m3;
  // Contact where -d0 + slope x < 0: x < d0 / slope (slope > 0 here) or x > (slope < 0).
  REQUIRE(std::abs(slope) > 1e-3);
  const double x0 = d0 / slope;  // depth zero crossing
  const double lo = slope > 0 ? -L / 2 : std::max(-L / 2, x0);
  const double hi = slope > 0 ? std::min(L / 2, x0) : L / 2;
  // F = k W int (d0 - slope x) dx ; moment about y of the face (lever x along the face).
  const double force = k * W * (d0 * (hi - lo) - slope * 0.5 * (hi * hi - lo * lo));
  const double first_moment =
      k * W * (d0 * 0.5 * (hi * hi - lo * lo) - slope * (hi * hi * hi - lo * lo * lo) / 3);
  CHECK(w.force.z() == Approx(force).epsilon(2e-3));
  CHECK(w.force.head<2>().norm() < 1e-12);
  // moment = sum (x * x_axis) x (f z): its magnitude is first_moment * |x_axis x z|.
  const double expected_moment = first_moment * rotation.col(0).cross(Vector3d::UnitZ()).norm();
  CHECK(w.moment.norm() == Approx(std::abs(expected_moment)).epsilon(2e-3));
  CHECK(w.samples_in_contact < contact.sampleCount());
  CHECK(w.samples_in_contact > 0);
}

TEST_CASE("Tissue damping adds c * rate while pressing, and never pulls the probe") {
  const auto config = boardTissue();
  const WinklerContact contact(config);
  PlaneTissue plane(Vector3d::Zero(), Vector3d::UnitZ());
  const double area = config.face_length_m * config.face_width_m;
  const double depth = 0.002, speed = 0.05;
  const ContactWrench pressing = contact.compute(plane, faceDown(), Vector3d(0, 0, -depth),
                                                 Vector3d(0, 0, -speed), Vector3d::Zero());
  CHECK(pressing.force.z() ==
        Approx(300.0 * depth + config.damping_n_s_per_m3 * area * speed).epsilon(1e-12));
  // Withdrawing faster than the tissue relaxes: the spring and damper would pull; the model clips.
  const ContactWrench withdrawing = contact.compute(plane, faceDown(), Vector3d(0, 0, -depth),
                                                    Vector3d(0, 0, 1.0), Vector3d::Zero());
  CHECK(withdrawing.force.z() == 0.0);
}

TEST_CASE("Friction opposes sliding with mu times the normal force") {
  const auto config = boardTissue();
  const WinklerContact contact(config);
  PlaneTissue plane(Vector3d::Zero(), Vector3d::UnitZ());
  const double depth = 0.004;
  const Vector3d slide(0.006, -0.008, 0.0);  // 10 mm/s, well above the slip speed
  const ContactWrench w =
      contact.compute(plane, faceDown(), Vector3d(0, 0, -depth), slide, Vector3d::Zero());
  const Vector3d tangential(w.force.x(), w.force.y(), 0.0);
  const double regularised =
      slide.norm() / std::hypot(slide.norm(), config.friction_slip_speed_m_s);
  CHECK(tangential.norm() ==
        Approx(config.friction_coefficient * w.force.z() * regularised).epsilon(1e-12));
  CHECK(tangential.normalized().dot(slide.normalized()) == Approx(-1.0).epsilon(1e-12));
  // Slow creep: friction is regularised to a linear drag, not a discontinuous jump.
  const Vector3d creep = slide * 1e-3;
  const ContactWrench slow =
      contact.compute(plane, faceDown(), Vector3d(0, 0, -depth), creep, Vector3d::Zero());
  CHECK(Vector3d(slow.force.x(), slow.force.y(), 0).norm() <
        0.02 * config.friction_coefficient * slow.force.z());
}

TEST_CASE("On a sphere the force is along the contact normal and below the flat-face value") {
  const WinklerContact contact(boardTissue());
  const double radius = 0.08, depth = 0.002;
  SphereTissue sphere(Vector3d::Zero(), radius);
  const ContactWrench w = contact.compute(sphere, faceDown(), Vector3d(0, 0, radius - depth),
                                          Vector3d::Zero(), Vector3d::Zero());
  CHECK(w.force.head<2>().norm() < 1e-9 * w.force.norm());  // symmetric face
  CHECK(w.force.z() > 0.0);
  CHECK(w.force.z() < 300.0 * depth);
  CHECK(w.samples_in_contact < contact.sampleCount());  // the face corners lift off
  CHECK(w.max_depth_m <= depth + 1e-12);
}

TEST_CASE("The contact model rejects bad parameters and computes without allocating") {
  auto bad = boardTissue();
  bad.samples_width = 0;
  CHECK_THROWS_WITH(WinklerContact(bad), Catch::Contains("samples_width"));
  bad = boardTissue();
  bad.winkler_modulus_n_per_m3 = -1;
  CHECK_THROWS_WITH(WinklerContact(bad), Catch::Contains("winkler_modulus_n_per_m3"));

  const WinklerContact contact(boardTissue());
  PlaneTissue plane(Vector3d::Zero(), Vector3d::UnitZ());
  ContactWrench w;
  const auto allocations = ius::testing::countAllocations([&] {
    for (int k = 0; k < 100; ++k) {
      w = contact.compute(plane, faceDown(), Vector3d(0, 0, -0.001 * (k % 5)), Vector3d(0.01, 0, 0),
                          Vector3d::Zero());
    }
  });
  CHECK(allocations == 0);
  CHECK(w.force.z() > 0.0);
}

TEST_CASE("In the plant the F/T sensor reports the tissue wrench in its own frame") {
  const auto board = ius::sim::testing::simBoard();
  ius::sim::PlantOptions options;
  options.sensor_noise = false;
  ius::sim::Plant plant(board, options);
  plant.reset(ius::sim::testing::homePosture());
  const ius::ft::ToolGravity tool(board);
  REQUIRE(tool.massKg() > 0.0);
  const Eigen::Isometry3d tcp = plant.state().probe_tcp;
  const Vector3d normal = -tcp.linear().col(2);  // tissue faces the probe face
  for (double depth : {0.001, 0.002, 0.004}) {
    PlaneTissue tissue(tcp.translation() + depth * normal, normal);
    plant.setTissue(&tissue);
    const auto& s = plant.state();
    CHECK((s.contact.force - 300.0 * depth * normal).norm() < 1e-9);
    // Sensor frame is parallel to the flange (and to the TCP) on the sim board: -z force.
    const Eigen::Isometry3d sensor = s.flange * Eigen::Translation3d(board.ft->on_flange.xyz);
    // The reading is the contact plus the weight of the probe the sensor carries.
    const ius::ft::Wrench weight = tool.inSensorFrame(sensor.linear());
    const ius::ft::Wrench contact = s.wrench_true - weight;
    const Vector3d expected_force = sensor.linear().transpose() * s.contact.force;
    CHECK((contact.head<3>() - expected_force).norm() < 1e-9);
    CHECK(contact[2] == Approx(-300.0 * depth).epsilon(1e-9));
    CHECK(contact.tail<3>().norm() < 1e-9);  // force on the sensor axis: no moment
  }
  plant.setTissue(nullptr);
}

TEST_CASE("In the plant the tissue pushes the uncompensated probe back out") {
  const auto board = ius::sim::testing::simBoard();
  ius::sim::PlantOptions options;
  options.sensor_noise = false;
  options.gravity = Eigen::Vector3d::Zero();  // no gravity: only the tissue acts
  options.joint_friction = false;
  ius::sim::Plant plant(board, options);
  plant.reset(ius::sim::testing::homePosture());
  const Eigen::Isometry3d tcp = plant.state().probe_tcp;
  const Vector3d normal = -tcp.linear().col(2);
  PlaneTissue tissue(tcp.translation() + 0.003 * normal, normal);
  plant.setTissue(&tissue);
  plant.setTorque(ius::sim::JointVector::Zero());
  for (int k = 0; k < 300 && plant.state().contact.samples_in_contact > 0; ++k) plant.step(0.001);
  // The probe has moved along the normal, out of the tissue.
  const double moved = normal.dot(plant.state().probe_tcp.translation() - tcp.translation());
  CHECK(moved > 0.0025);
  CHECK(plant.state().contact.samples_in_contact < plant.contactModel().sampleCount());
}
