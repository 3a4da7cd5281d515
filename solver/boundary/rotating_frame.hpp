// Rotating reference frame about the machine (+z, "3") axis: eqs. (12)-(13).
// b = −2 ω×u − ω×(ω×x): centripetal ω²(x, y, 0) at x^n; Coriolis (2ωu_y, −2ωu_x, 0).
// Deviation from the paper: eq. (13) evaluates Coriolis with u^{n−1/2}; an explicit Coriolis term grows the kinetic
// energy by (2ωΔt)² per step (0.8 % in amplitude over 10 ms at 20,000 rpm, comparable to the damping being measured).
// We centre it at t^n, u = ½(u^{n−1/2} + u^{n+1/2}), solved exactly per node: Coriolis then does no work, as in nature.
#pragma once

namespace tamale {

/// Centripetal body force per unit mass of eq. (13) at position (x, y).
inline void centripetal_acceleration(double omega, double x, double y, double& ax, double& ay) noexcept {
  ax = omega * omega * x;
  ay = omega * omega * y;
}

/// v⁺ = v⁻ + Δt [a − 2ω × ½(v⁻ + v⁺)] for ω along z, solved for v⁺ (x, y components; z is unaffected).
inline void advance_velocity_with_coriolis(double omega, double dt, double ax, double ay, double& vx,
                                           double& vy) noexcept {
  const double c = dt * omega;
  const double rx = vx + dt * ax + c * vy;
  const double ry = vy + dt * ay - c * vx;
  const double inv = 1.0 / (1.0 + c * c);
  vx = (rx + c * ry) * inv;
  vy = (ry - c * rx) * inv;
}

}  // namespace tamale
