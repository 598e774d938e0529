#pragma once
// The model's name (and the vector names of its API), for the headers that take a model by reference and need nothing of the
// generated types: including them does not rebuild a file when a type is added (effector_types.h).

#include <Eigen/Core>

namespace backsub {

template <typename Scalar>
using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

template <typename Scalar>
class ModelTpl;  // model.h
using Model = ModelTpl<double>;

}  // namespace backsub
