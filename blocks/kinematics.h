// Differential-drive kinematics, the reference paper's equations 1-5, as pure functions.
//
// Sign convention (see engine/core/geometry.h): a positive rotation rate, curvature or turning
// radius turns the robot towards a growing heading, which is to its left. That is the case
// vR > vL, so equations 1 and 3 hold with their literal signs.
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>

namespace formica::kinematics {

struct Wheels {
  double left = 0;
  double right = 0;
};

/// Eq. 2: speed of the robot's centre.
inline double centre_speed(Wheels w) {
  return 0.5 * (w.left + w.right);
}

/// Eq. 3: rotation rate (rad/s), positive to the left.
inline double rotation_rate(Wheels w, double separation) {
  return (w.right - w.left) / separation;
}

/// Eq. 1: signed turning radius R = L/2 (vR + vL)/(vR - vL), or nothing for straight motion
/// (|vR - vL| <= straight_tolerance, or a radius too large for a double). Turning in place
/// (vR = -vL) is R = 0.
inline std::optional<double> turning_radius(Wheels w, double separation,
                                            double straight_tolerance) {
  double diff = w.right - w.left;
  if (std::abs(diff) <= straight_tolerance) return std::nullopt;
  double r = 0.5 * separation * (w.right + w.left) / diff;
  if (!std::isfinite(r)) return std::nullopt;
  return r;
}

/// Eq. 4 in terms of the curvature k = 1/R, which is 0 for straight motion, so nothing is
/// ever divided: vR = vT (1 + k L/2), vL = vT (1 - k L/2).
inline Wheels wheels_from_curvature(double speed, double curvature, double separation) {
  double half = 0.5 * speed * curvature * separation;
  return {speed - half, speed + half};
}

/// Eq. 4 literally: vR = vT + vT L/(2R), vL = vT - vT L/(2R). |R| >= straight_radius is
/// straight motion (vR = vL = vT). A standing robot (vT = 0) has both wheels at 0 whatever R
/// is. R = 0 with vT != 0 asks for an infinite rotation rate: nothing.
inline std::optional<Wheels> wheels_from_radius(double speed, double radius, double separation,
                                                double straight_radius) {
  if (speed == 0) return Wheels{0, 0};
  if (std::abs(radius) >= straight_radius) return Wheels{speed, speed};
  if (radius == 0) return std::nullopt;
  double term = speed * separation / (2 * radius);
  return Wheels{speed - term, speed + term};
}

/// Eq. 2 and 3 inverted: vR = vT + w L/2, vL = vT - w L/2 (turning in place is vT = 0).
inline Wheels wheels_from_rate(double speed, double omega, double separation) {
  double half = 0.5 * omega * separation;
  return {speed - half, speed + half};
}

/// Eq. 5 literally: v / (|vR| + |vL|) for both wheels, so that |vR| + |vL| = 1 (and both
/// lie in [-1, 1]). Two zero wheels stay zero.
inline Wheels normalize_paper(Wheels w) {
  double sum = std::abs(w.left) + std::abs(w.right);
  if (sum == 0) return {0, 0};
  return {w.left / sum, w.right / sum};
}

/// Wheel speeds (m/s) to drive powers in [-1, 1], where power 1 is `max_speed`: divides by
/// max(max_speed, |vR|, |vL|). Commands within the drive's range keep their magnitude (slow
/// stays slow); faster ones are scaled down together, keeping the ratio vR/vL and so the
/// turning radius.
inline Wheels normalize_to_power(Wheels w, double max_speed) {
  double d = std::max({max_speed, std::abs(w.left), std::abs(w.right)});
  return {w.left / d, w.right / d};
}

/// Moves `current` towards `target`, changing no wheel by more than `max_step`. Both
/// changes are scaled by the same factor, so the pair moves in a straight line towards the
/// command in (vL, vR) space.
inline Wheels limit_change(Wheels current, Wheels target, double max_step) {
  double dl = target.left - current.left;
  double dr = target.right - current.right;
  double m = std::max(std::abs(dl), std::abs(dr));
  if (m <= max_step) return target;
  double k = max_step / m;
  return {current.left + k * dl, current.right + k * dr};
}

}  // namespace formica::kinematics
