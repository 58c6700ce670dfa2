#include "bench/peers/cgal_aabb_query.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <vector>

namespace ius::bench::peers {

namespace {
using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Triangle = Kernel::Triangle_3;
using Iterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, Iterator>;
using Traits = CGAL::AABB_traits<Kernel, Primitive>;
using AabbTree = CGAL::AABB_tree<Traits>;
}  // namespace

struct CgalAabbQuery::Tree {
  std::vector<Triangle> triangles;
  AabbTree tree;
};

CgalAabbQuery::CgalAabbQuery(const geometry::TriangleMesh& mesh) : tree_(std::make_unique<Tree>()) {
  tree_->triangles.reserve(mesh.triangles.size());
  const auto point = [&](int v) {
    const Eigen::Vector3d& x = mesh.vertices[static_cast<std::size_t>(v)];
    return Point(x.x(), x.y(), x.z());
  };
  for (const auto& t : mesh.triangles)
    tree_->triangles.emplace_back(point(t[0]), point(t[1]), point(t[2]));
  tree_->tree.insert(tree_->triangles.cbegin(), tree_->triangles.cend());
  tree_->tree.build();
  tree_->tree.accelerate_distance_queries();
}

CgalAabbQuery::~CgalAabbQuery() = default;

PeerAnswer CgalAabbQuery::closest(const Eigen::Vector3d& p, int warm_triangle) {
  const Point query(p.x(), p.y(), p.z());
  AabbTree::Point_and_primitive_id answer;
  if (warm_triangle >= 0) {
    const Iterator hint_triangle = tree_->triangles.cbegin() + warm_triangle;
    const AabbTree::Point_and_primitive_id hint(hint_triangle->vertex(0), hint_triangle);
    answer = tree_->tree.closest_point_and_primitive(query, hint);
  } else {
    answer = tree_->tree.closest_point_and_primitive(query);
  }
  PeerAnswer result;
  result.point = Eigen::Vector3d(answer.first.x(), answer.first.y(), answer.first.z());
  result.triangle = static_cast<int>(answer.second - tree_->triangles.cbegin());
  return result;
}

}  // namespace ius::bench::peers
