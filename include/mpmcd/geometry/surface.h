#ifndef mpmcd_geometry_surface_h
#define mpmcd_geometry_surface_h

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <array>
#include <vector>

namespace mpmcd
{
  using namespace dealii;

  /**
   * Update @p best with the signed distance t of the crossing
   * origin + t direction of the line through @p origin along the unit
   * direction @p direction with the triangle @p a, @p b, @p c, if its |t|
   * is smaller (Moeller-Trumbore). The barycentric coordinates may lie
   * 1e-12 outside the triangle, so that a line through an edge or a vertex
   * shared by several triangles crosses at least one of them; a line in the
   * triangle's plane crosses it where it crosses its edges.
   */
  void
  add_triangle_crossing(const Point<3>     &a,
                        const Point<3>     &b,
                        const Point<3>     &c,
                        const Point<3>     &origin,
                        const Tensor<1, 3> &direction,
                        double             &best);

  /**
   * Volume enclosed by the closed surface of the triangles @p triangles
   * over @p points (counter-clockwise seen from outside), by the divergence
   * theorem: the sum of the signed volumes of the tetrahedra from the first
   * point to each triangle.
   */
  double
  enclosed_volume(const std::vector<Point<3>>                    &points,
                  const std::vector<std::array<unsigned int, 3>> &triangles);

  /**
   * Split the longest edge of the surface of @p triangles over @p points at
   * its midpoint, in both triangles that share it (the orientation kept),
   * until no edge is longer than @p max_spacing: longest-edge bisection,
   * conforming because the edge split is the longest of both its
   * triangles. The midpoints are appended to @p points, the new triangles
   * to @p triangles. Returns for each inserted point the index of the end
   * of its edge with the lower index.
   */
  std::vector<unsigned int>
  bisect_long_edges(std::vector<Point<3>>                    &points,
                    std::vector<std::array<unsigned int, 3>> &triangles,
                    const double                              max_spacing);

  /**
   * The geodesic sphere of radius @p radius about @p center: the
   * icosahedron with the corners (0, +-1, +-phi) and their cyclic
   * permutations, each face split into n^2 triangles (the points along the
   * icosahedron's edges shared), projected onto the sphere; n the smallest
   * even number for which no edge is longer than @p spacing. Its 10 n^2 + 2
   * points into @p points, its 20 n^2 triangles (counter-clockwise seen from
   * outside) into @p triangles. With n even, the six points where the axes
   * through the centre cross the sphere are points of it.
   */
  void
  geodesic_sphere(const Point<3>                           &center,
                  const double                              radius,
                  const double                              spacing,
                  std::vector<Point<3>>                    &points,
                  std::vector<std::array<unsigned int, 3>> &triangles);

  /**
   * The surface of the axis-parallel box from @p lower to @p upper: each
   * face split into a grid of rectangles no wider than @p spacing in either
   * direction (the points along the box's edges and corners shared), two
   * triangles each, counter-clockwise seen from outside. Points into
   * @p points, triangles into @p triangles.
   */
  void
  box_surface(const Point<3>                           &lower,
              const Point<3>                           &upper,
              const double                              spacing,
              std::vector<Point<3>>                    &points,
              std::vector<std::array<unsigned int, 3>> &triangles);
} // namespace mpmcd

#endif
