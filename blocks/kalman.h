// A constant-velocity Kalman filter in the plane: state [x, z, vx, vz], position measured
// (a GPS fix). The paper suggests a Kalman filter for real, noisy GPS.
//
// The process noise is continuous white acceleration of spectral density q (m^2/s^3) on
// each axis, discretised exactly for a step dt:
//   Q_axis = q [[dt^3/3, dt^2/2], [dt^2/2, dt]].
// Because this Q is exact, predicting over dt1 then dt2 gives the same result as predicting
// over dt1 + dt2, so a predict-only tick between fixes changes nothing that follows.
#pragma once

#include <Eigen/Dense>

namespace formica::kalman {

// Unaligned, so that the filter may live in any block's state storage.
using Vec2 = Eigen::Matrix<double, 2, 1, Eigen::DontAlign>;
using Vec4 = Eigen::Matrix<double, 4, 1, Eigen::DontAlign>;
using Mat2 = Eigen::Matrix<double, 2, 2, Eigen::DontAlign>;
using Mat4 = Eigen::Matrix<double, 4, 4, Eigen::DontAlign>;
using Mat24 = Eigen::Matrix<double, 2, 4, Eigen::DontAlign>;
using Mat42 = Eigen::Matrix<double, 4, 2, Eigen::DontAlign>;

struct ConstantVelocity2D {
  Vec4 x = Vec4::Zero();
  Mat4 p = Mat4::Identity();

  /// Starts at a fix with unknown velocity: position sigma r, velocity sigma v0.
  void init(double px, double pz, double r, double v0) {
    x << px, pz, 0, 0;
    p.setZero();
    p(0, 0) = p(1, 1) = r * r;
    p(2, 2) = p(3, 3) = v0 * v0;
  }

  void predict(double dt, double q) {
    Mat4 f = Mat4::Identity();
    f(0, 2) = f(1, 3) = dt;
    Mat4 qm = Mat4::Zero();
    double q11 = q * dt * dt * dt / 3;
    double q12 = q * dt * dt / 2;
    double q22 = q * dt;
    qm(0, 0) = qm(1, 1) = q11;
    qm(0, 2) = qm(2, 0) = qm(1, 3) = qm(3, 1) = q12;
    qm(2, 2) = qm(3, 3) = q22;
    x = f * x;
    p = f * p * f.transpose() + qm;
  }

  /// A position measurement with sigma r on each axis. The Joseph form keeps P symmetric
  /// and positive definite despite rounding.
  void update(double mx, double mz, double r) {
    Mat24 h = Mat24::Zero();
    h(0, 0) = h(1, 1) = 1;
    Mat2 rm = Mat2::Identity() * (r * r);
    Vec2 m(mx, mz);
    Mat2 s = h * p * h.transpose() + rm;
    Mat42 k = p * h.transpose() * s.inverse();
    x = x + k * (m - h * x);
    Mat4 a = Mat4::Identity() - k * h;
    p = a * p * a.transpose() + k * rm * k.transpose();
    p = 0.5 * (p + p.transpose()).eval();
  }
};

}  // namespace formica::kalman
