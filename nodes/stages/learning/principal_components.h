#pragma once
// Principal components of a stack of maps (rows), for the VAE's linear path
// to start from: the linear code that a KL-free, noise-free autoencoder
// would converge to, computed in closed form instead of in thousands of
// optimizer steps. Plain Eigen.
#include <Eigen/Dense>

namespace furrow {

struct PrincipalComponents {
  Eigen::VectorXf mean;        // T
  Eigen::MatrixXf directions;  // T × k, orthonormal columns, largest variance first
  Eigen::VectorXf sd;          // k: standard deviation of the data along each direction
};

// `rows`: N × T (one map per row). Components with (numerically) no variance
// are dropped, so k ≤ min(count, N − 1). Uses at most `max_rows` rows,
// evenly strided (the N × N Gram matrix is what it decomposes).
PrincipalComponents principal_components(const Eigen::Ref<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>& rows,
                                         int count, int max_rows = 1000);

}  // namespace furrow
