#pragma once
#include "core/tet_mesh.hpp"

#include <filesystem>
#include <random>
#include <string>

namespace beatfield::test {

// A fresh empty folder under the system temp dir, unique per test.
std::filesystem::path temp_dir(const std::string& name);

// Box mesh with interior vertices moved randomly by up to `fraction` of the spacing, so the mesh
// is unstructured but valid (P1; elevate with make_quadratic for straight-sided P2).
TetMesh perturbed_box(int n, double fraction, unsigned seed);

// Euclidean distance from x to the triangle (a, b, c), mm.
double point_triangle_distance(const Eigen::Vector3d& x, const Eigen::Vector3d& a,
                               const Eigen::Vector3d& b, const Eigen::Vector3d& c);

std::string read_text(const std::filesystem::path& file);
void write_text(const std::filesystem::path& file, const std::string& text);

} // namespace beatfield::test
