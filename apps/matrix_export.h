#pragma once
// Named matrices as a NumPy .npz archive (numpy.load) or a MATLAB v5 .mat file
// (scipy.io.loadmat, MATLAB's load): double, complex double and string-list variables.

#include <Eigen/Core>
#include <string>
#include <variant>
#include <vector>

namespace backsub::cli {

using ExportValue = std::variant<Eigen::MatrixXd, Eigen::MatrixXcd, std::vector<std::string>>;

struct ExportVariable {
  std::string name;
  ExportValue value;
};

// The file's bytes, format by extension of `path`: ".npz" or ".mat". Throws InputError (naming
// --out) for any other extension.
std::string exportBytes(const std::string& path, const std::vector<ExportVariable>& variables);

}  // namespace backsub::cli
