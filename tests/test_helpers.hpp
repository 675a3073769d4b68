#pragma once
#include "core/tet_mesh.hpp"
#include "data/heart_model.hpp"
#include "ep/single_cell.hpp"

#include <filesystem>
#include <random>
#include <string>

namespace beatfield::test {

// The built-in model at the coarse preset, built once per test process (cached on disk under
// BEATFIELD_TEST_CACHE across processes).
const data::HeartModel& coarse_model();

// A fresh empty folder under the system temp dir, unique per test.
std::filesystem::path temp_dir(const std::string& name);

// Box mesh with interior vertices moved randomly by up to `fraction` of the spacing, so the mesh
// is unstructured but valid (P1; elevate with make_quadratic for straight-sided P2).
TetMesh perturbed_box(int n, double fraction, unsigned seed);

// Euclidean distance from x to the triangle (a, b, c), mm.
double point_triangle_distance(const Eigen::Vector3d& x, const Eigen::Vector3d& a,
                               const Eigen::Vector3d& b, const Eigen::Vector3d& c);

// Calcium of the Rice et al. 2008 test transient (their Table 3): diastolic 0.09 uM, rising 5 ms
// into the trace with time constants 20 and 110 ms to `peak_uM`; sampled every 0.1 ms for 1 s.
ep::CellTrace rice_test_calcium(double peak_uM);

std::string read_text(const std::filesystem::path& file);
void write_text(const std::filesystem::path& file, const std::string& text);

} // namespace beatfield::test
