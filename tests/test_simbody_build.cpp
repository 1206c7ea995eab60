// Guards the NDEBUG pitfall (ARCHITECTURE.md): Debian's Simbody library was built without
// NDEBUG and its headers change State's layout under it, so a unit compiled with NDEBUG
// crashes in realizeTopology(). This file includes Simbody directly (not through
// model/simbody_guard.h) and is compiled with the project's flags: if -DNDEBUG ever came back
// it would fail here, first by the static check, and at run time by the segfault itself.
#include <gtest/gtest.h>

#include <Simbody.h>

#include <cmath>

TEST(SimbodyBuild, ProjectFlagsDoNotDefineNDEBUG) {
#ifdef NDEBUG
  FAIL() << "NDEBUG is defined: Simbody's State layout no longer matches the library";
#else
  SUCCEED();
#endif
}

TEST(SimbodyBuild, RealizesAPendulumAndGetsItsAcceleration) {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  SimTK::Force::UniformGravity gravity(forces, matter, SimTK::Vec3(0, -9.81, 0));
  const double length = 0.7, mass = 1.5;
  SimTK::Body::Rigid bob(SimTK::MassProperties(mass, SimTK::Vec3(0), SimTK::Inertia(0)));
  SimTK::MobilizedBody::Pin pendulum(matter.updGround(), SimTK::Transform(), bob,
                                     SimTK::Transform(SimTK::Vec3(0, length, 0)));
  SimTK::State state = system.realizeTopology();  // segfaults under a layout mismatch
  const double theta = 0.4;
  pendulum.setOneQ(state, 0, theta);
  system.realize(state, SimTK::Stage::Acceleration);
  EXPECT_NEAR(pendulum.getOneUDot(state, 0), -9.81 / length * std::sin(theta), 1e-12);
}
