#pragma once
/// \file
/// Short names for the fixed-size Eigen types used throughout hrom, templated on
/// the scalar so the same code runs with double and with automatic-differentiation
/// scalars.
#include <Eigen/Core>  // headers that need Geometry or LU include <Eigen/Dense> themselves

namespace hrom {

/// Column vectors of 2, 3, 4, 6 and any size, and 3x3, 4x4 and any-size matrices, of scalar S.
///@{
template <class S> using Vec2 = Eigen::Matrix<S, 2, 1>;
template <class S> using Vec3 = Eigen::Matrix<S, 3, 1>;
template <class S> using Vec4 = Eigen::Matrix<S, 4, 1>;
template <class S> using Vec6 = Eigen::Matrix<S, 6, 1>;
template <class S> using Mat3 = Eigen::Matrix<S, 3, 3>;
template <class S> using Mat4 = Eigen::Matrix<S, 4, 4>;
template <class S> using VecX = Eigen::Matrix<S, Eigen::Dynamic, 1>;
template <class S> using MatX = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
///@}

}  // namespace hrom
