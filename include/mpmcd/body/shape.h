#ifndef mpmcd_body_shape_h
#define mpmcd_body_shape_h

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace mpmcd
{
  using namespace dealii;

  /**
   * The initial shape of a body: what is inside, its bounding box, and its
   * outline as a closed polyline (2D) or a closed triangulated surface
   * (3D).
   */
  template <int dim>
  class Shape
  {
  public:
    /**
     * Destructor.
     */
    virtual ~Shape() = default;

    /**
     * Whether @p p lies inside (or on) the shape.
     */
    virtual bool
    contains(const Point<dim> &p) const = 0;

    /**
     * Lower corner of the bounding box.
     */
    virtual Point<dim>
    bounding_box_lower() const = 0;

    /**
     * Upper corner of the bounding box.
     */
    virtual Point<dim>
    bounding_box_upper() const = 0;

    /**
     * Area of the shape (volume in 3D).
     */
    virtual double
    measure() const = 0;

    /**
     * Points on the outline, in counter-clockwise order, no two
     * consecutive ones farther apart than @p spacing (2D); the vertices of
     * surface_triangles() for the same @p spacing (3D).
     */
    virtual std::vector<Point<dim>>
    outline(const double spacing) const = 0;

    /**
     * The triangles of the closed surface over the points of
     * outline(@p spacing), as indices into them, counter-clockwise seen
     * from outside (3D); empty in 2D, where the outline's segments join
     * consecutive points. This default throws in 3D.
     */
    virtual std::vector<std::array<unsigned int, 3>>
    surface_triangles(const double spacing) const;
  };



  /**
   * A disk (a ball in 3D). Its surface in 3D is a geodesic sphere: the
   * icosahedron with each face split into n^2 triangles, projected onto the
   * sphere, n the smallest even number for which no edge is longer than
   * the spacing (even: the six points where the axes through the centre
   * leave the ball are vertices, so that the ball touches an
   * axis-parallel wall there).
   */
  template <int dim>
  class Disk : public Shape<dim>
  {
  public:
    /**
     * Constructor.
     */
    Disk(const Point<dim> &center, const double radius);

    bool
    contains(const Point<dim> &p) const override;

    Point<dim>
    bounding_box_lower() const override;

    Point<dim>
    bounding_box_upper() const override;

    double
    measure() const override;

    std::vector<Point<dim>>
    outline(const double spacing) const override;

    std::vector<std::array<unsigned int, 3>>
    surface_triangles(const double spacing) const override;

  private:
    const Point<dim> center;
    const double     radius;
  };



  /**
   * An axis-parallel rectangle (a box in 3D). Its surface in 3D: each face
   * split into a grid of rectangles no wider than the spacing in either
   * direction (the diagonals up to sqrt(2) times it), two triangles each.
   */
  template <int dim>
  class Rectangle : public Shape<dim>
  {
  public:
    /**
     * Constructor.
     */
    Rectangle(const Point<dim> &lower, const Point<dim> &upper);

    bool
    contains(const Point<dim> &p) const override;

    Point<dim>
    bounding_box_lower() const override;

    Point<dim>
    bounding_box_upper() const override;

    double
    measure() const override;

    std::vector<Point<dim>>
    outline(const double spacing) const override;

    std::vector<std::array<unsigned int, 3>>
    surface_triangles(const double spacing) const override;

  private:
    const Point<dim> lower;
    const Point<dim> upper;
  };



  /**
   * @p v turned by @p angle (radians, counter-clockwise) about the z axis,
   * with deal.II's Physics::Transformations::Rotations.
   */
  template <int dim>
  Tensor<1, dim>
  rotate_about_z(const Tensor<1, dim> &v, const double angle);

  /**
   * A shape turned by an angle about the origin (2D only: the constructor
   * throws in 3D).
   */
  template <int dim>
  class RotatedShape : public Shape<dim>
  {
  public:
    /**
     * Turn @p shape by @p angle (radians, counter-clockwise) about the
     * origin.
     */
    RotatedShape(std::unique_ptr<Shape<dim>> shape, const double angle);

    bool
    contains(const Point<dim> &p) const override;

    Point<dim>
    bounding_box_lower() const override;

    Point<dim>
    bounding_box_upper() const override;

    double
    measure() const override;

    std::vector<Point<dim>>
    outline(const double spacing) const override;

  private:
    const std::unique_ptr<Shape<dim>> shape;
    const double                      angle;
    Point<dim>                        lower;
    Point<dim>                        upper;
  };



  /**
   * One material point as seeded: where it is and the part of the shape it
   * stands for.
   */
  template <int dim>
  struct SeedPoint
  {
    /** Centroid of the part of the shape inside the point's sub-cell. */
    Point<dim> location;
    /** Area (volume) of the part of the shape inside the sub-cell. */
    double volume;
  };



  /**
   * Seed material points over @p shape: each cell of size @p h of the grid
   * whose lower corner is @p grid_lower is split into
   * @p points_per_direction^dim sub-cells, and every sub-cell that the shape
   * covers by more than a thousandth gets a point at the centroid of the
   * covered part, carrying its area. The areas are measured by sampling each
   * cut sub-cell with a 16^dim grid of sub-points.
   */
  template <int dim>
  std::vector<SeedPoint<dim>>
  seed_points(const Shape<dim>  &shape,
              const Point<dim>  &grid_lower,
              const double       h,
              const unsigned int points_per_direction);
} // namespace mpmcd

#endif
