// Sphere contact against the terrain (flat ground z = 0 and an optional axis-aligned box standing on it), and
// the stiction-capable contact force used by the plant. Plain functions of geometry and state: testable alone.
//
// Normal force (Hunt-Crossley on Hertz): F_n = K d^1.5 (1 + 1.5 c d_dot), K = 4/3 E* sqrt(r), clipped at 0;
//   d the penetration (m), d_dot its rate, E* the plane-strain modulus, c the dissipation (s/m).
// Tangential force: an elastic anchor set at touchdown. The tangential displacement s of the contact point from
//   its anchor integrates the slip velocity v_t (s <- s + h v_t); F_t = -k_t s - c_t v_t while |F_t| <= mu_s F_n
//   (stick: no creep); beyond it F_t = mu_d F_n F_t/|F_t| and the anchor slides so that k_t |s| = mu_d F_n.
#pragma once

#include <SimTKcommon.h>

namespace neuroloco::sim {

struct Box {
  SimTK::Vec3 lo, hi;  // world corners, lo < hi
};

struct TerrainGeometry {
  bool has_box = false;
  Box box{};
};

struct SurfaceContact {
  double depth;       // penetration, m (> 0 in contact)
  SimTK::Vec3 n;      // unit normal out of the surface, world
  SimTK::Vec3 point;  // the sphere's deepest point (center - r n), world
};

// Surfaces: 0 ground, 1 box. Returns true and fills `out` when the sphere penetrates that surface.
bool ground_contact(const SimTK::Vec3& c, double r, SurfaceContact& out);
bool box_contact(const SimTK::Vec3& c, double r, const Box& box, SurfaceContact& out);
constexpr int kSurfaces = 2;

// Signed gap of the sphere's lowest point above the surface under it (m; negative while penetrating):
// min over the ground and the box of (distance from the centre to the surface - r).
double clearance(const SimTK::Vec3& c, double r, const TerrainGeometry& terrain);

struct ContactModel {
  double modulus;       // E*, Pa
  double dissipation;   // c, s/m
  double max_damping;   // N s/m: 1.5 c F_hertz saturates here
  double mu_static, mu_dynamic;
  double kt, ct;        // tangential stiffness N/m, damping N s/m
};

struct TangentState {
  SimTK::Vec3 s = SimTK::Vec3(0);     // displacement from the anchor, world (m)
  bool active = false;  // in contact at the start of the step
};

// Force on the sphere (world, N) at one surface contact; `v` is the velocity of the sphere's material point at
// the contact. `next` receives the tangent state after a step of h seconds.
SimTK::Vec3 contact_force(const SurfaceContact& k, const SimTK::Vec3& v, double r, const ContactModel& m,
                          const TangentState& cur, double h, TangentState& next);

}  // namespace neuroloco::sim
