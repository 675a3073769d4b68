#include "data/nearest_points.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Search_traits_adapter.h>
#include <CGAL/property_map.h>
#include <boost/iterator/zip_iterator.hpp>
#include <vector>

namespace beatfield::data {
namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using PointIndex = boost::tuple<K::Point_3, int>;
using Traits =
    CGAL::Search_traits_adapter<PointIndex, CGAL::Nth_of_tuple_property_map<0, PointIndex>,
                                CGAL::Search_traits_3<K>>;
using Search = CGAL::Orthogonal_k_neighbor_search<Traits>;
} // namespace

struct NearestPoints::Tree {
  Search::Tree tree;
};

NearestPoints::NearestPoints(const Eigen::Matrix3Xd& points) : tree_(std::make_unique<Tree>()) {
  std::vector<K::Point_3> p;
  std::vector<int> index;
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    p.emplace_back(points(0, i), points(1, i), points(2, i));
    index.push_back(static_cast<int>(i));
  }
  tree_->tree.insert(boost::make_zip_iterator(boost::make_tuple(p.begin(), index.begin())),
                     boost::make_zip_iterator(boost::make_tuple(p.end(), index.end())));
  tree_->tree.build();
}

NearestPoints::~NearestPoints() = default;

int NearestPoints::nearest(const Eigen::Vector3d& x) const {
  Search search(tree_->tree, K::Point_3(x.x(), x.y(), x.z()), 1);
  return boost::get<1>(search.begin()->first);
}

} // namespace beatfield::data
