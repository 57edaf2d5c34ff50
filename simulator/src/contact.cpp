#include "simulator/contact.hpp"

#include <algorithm>
#include <cmath>

namespace neuroloco::sim {

using SimTK::Vec3;

bool ground_contact(const Vec3& c, double r, SurfaceContact& out) {
  const double d = r - c[2];
  if (d <= 0) return false;
  out.depth = d;
  out.n = Vec3(0, 0, 1);
  out.point = Vec3(c[0], c[1], c[2] - r);
  return true;
}

bool box_contact(const Vec3& c, double r, const Box& b, SurfaceContact& out) {
  // Closest point of the box to the centre.
  const Vec3 q(std::clamp(c[0], b.lo[0], b.hi[0]), std::clamp(c[1], b.lo[1], b.hi[1]),
               std::clamp(c[2], b.lo[2], b.hi[2]));
  const Vec3 dv = c - q;
  const double dist2 = dv.normSqr();
  if (dist2 >= r * r) return false;
  if (dist2 > 1e-24) {  // centre outside: normal from the closest point (faces, edges and corners alike)
    const double dist = std::sqrt(dist2);
    out.n = dv / dist;
    out.depth = r - dist;
  } else {  // centre inside (deep): push out through the nearest face (never the bottom: the ground is there)
    const double gaps[5] = {c[0] - b.lo[0], b.hi[0] - c[0], c[1] - b.lo[1], b.hi[1] - c[1], b.hi[2] - c[2]};
    const Vec3 normals[5] = {Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, -1, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
    int best = 0;
    for (int i = 1; i < 5; ++i)
      if (gaps[i] < gaps[best]) best = i;
    out.n = normals[best];
    out.depth = r + gaps[best];
  }
  out.point = c - r * out.n;
  return true;
}

double clearance(const Vec3& c, double r, const TerrainGeometry& t) {
  double gap = c[2] - r;
  if (t.has_box) {
    const Box& b = t.box;
    const Vec3 q(std::clamp(c[0], b.lo[0], b.hi[0]), std::clamp(c[1], b.lo[1], b.hi[1]),
                 std::clamp(c[2], b.lo[2], b.hi[2]));
    double d = (c - q).norm();
    if (d == 0) d = -std::min({c[0] - b.lo[0], b.hi[0] - c[0], c[1] - b.lo[1], b.hi[1] - c[1], b.hi[2] - c[2]});
    gap = std::min(gap, d - r);
  }
  return gap;
}

Vec3 contact_force(const SurfaceContact& k, const Vec3& v, double r, const ContactModel& m,
                   const TangentState& cur, double h, TangentState& next) {
  // Normal: Hunt-Crossley on Hertz, F_n = K d^1.5 (1 + 1.5 c d_dot), K = 4/3 E* sqrt(r); its damping coefficient
  // 1.5 c K d^1.5 (N s/m) saturates at max_damping (the plant keeps that below m/h of the lightest body with a
  // contact sphere, where explicit integration of the damper stays stable).
  const double vn = SimTK::dot(v, k.n);  // > 0 separating
  const double K = (4.0 / 3.0) * m.modulus * std::sqrt(r);
  const double elastic = K * k.depth * std::sqrt(k.depth);
  const double damping = std::min(1.5 * m.dissipation * elastic, m.max_damping);
  const double fn = std::max(0.0, elastic - damping * vn);

  // Tangential: anchor spring from touchdown (s = 0 at touchdown), kept in the tangent plane.
  const Vec3 vt = v - vn * k.n;
  Vec3 s = cur.active ? cur.s : Vec3(0);
  s -= SimTK::dot(s, k.n) * k.n;
  Vec3 ft = -m.kt * s - m.ct * vt;
  const double ft_mag = ft.norm();
  next.active = true;
  if (ft_mag <= m.mu_static * fn) {
    next.s = s + h * vt;  // stick: the anchor stays, the point's slip accumulates
  } else {
    // Slide: Coulomb force along the trial direction; the anchor follows so the spring alone carries it.
    ft = (ft_mag > 0 ? m.mu_dynamic * fn / ft_mag : 0.0) * ft;
    next.s = -ft / m.kt;
  }
  return fn * k.n + ft;
}

}  // namespace neuroloco::sim
