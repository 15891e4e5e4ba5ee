#ifndef mpmcd_scene_initial_overlap_h
#define mpmcd_scene_initial_overlap_h

#include <mpmcd/scene/parameters.h>

namespace mpmcd
{
  /**
   * Refuse a scene whose bodies overlap each other at the start (more than
   * touching): throws, naming both bodies and where the input gives them
   * (Parameters::body_name()), with the depth of the overlap. Two disks
   * overlap when the sum of their radii exceeds the distance of their
   * centres by more than 1e-9 'Grid/Cell size' (the tolerance of the wall
   * check: touching grains of a packing file, written with 17 digits, pass);
   * other shapes when their outlines (spacing h/4) share more than an area
   * of 1e-9 h^2.
   *
   * Cost: linear in the number of bodies for bodies of similar size. The
   * bounding boxes are put into a uniform grid of buckets, about as many as
   * bodies, each box into every bucket it meets; a pair is tested only in
   * the bucket that holds the lower corner of the intersection of its
   * boxes, so once.
   */
  template <int dim>
  void
  check_initial_overlaps(const Parameters<dim> &parameters);
} // namespace mpmcd

#endif
