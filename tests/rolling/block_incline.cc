// A soft block (1 mm x 0.5 mm, E = 10 MPa, nu = 0.45) on the 45 degree
// incline of prm/rolling.prm at h = 5e-5 m, dt = 10 us, with contacts at the
// grid lines ('Contact/Wall contacts = grid lines'). Gravity is ramped up
// over 2 ms ('Physics/Gravity ramp time'), so that the undamped elastic
// block is loaded without the shock that would make its contact forces
// drop to zero each period; then, over the 8 ms after the ramp:
//  * mu = 1.5 > tan(theta), inclined wall: the block stays (its centre
//    moves by less than 1% of h);
//  * mu = 0.5 < tan(theta), inclined wall and turned gravity: it slides
//    with the acceleration g (sin(theta) - mu cos(theta)) within 2%.
// (The block that should stay on a wall along a grid line with turned
// gravity creeps: it is not asserted here, see doc/step-2.)

#include "rolling_common.h"

namespace
{
  // Along-slope travel and velocity change after the ramp.
  void
  run(const std::string &method,
      const double       mu,
      double            &travel,
      double            &normal_travel,
      double            &acceleration)
  {
    const double            ramp = 2e-3;
    const mpmcd::Statistics s    = mpmcd_tests::run_scene(
      SOURCE_DIR "/../../prm/rolling.prm",
      {{"Grid/Cell size", "5e-5"},
          {"Time/End time", "0.01"},
          {"Physics/Incline method", method},
          {"Physics/Gravity ramp time", mpmcd::format_number(ramp)},
          {"Contact/Wall contacts", "grid lines"},
          {"Walls/incline/Friction coefficient", mpmcd::format_number(mu)},
          {"Bodies/Body 0/Shape", "rectangle"},
          {"Bodies/Body 0/Lower corner", "-5e-4, 0"},
          {"Bodies/Body 0/Upper corner", "5e-4, 5e-4"}});
    Tensor<1, 2> down, normal;
    rolling::directions(method, M_PI / 4, down, normal);
    unsigned int first = 0;
    while (s.get("time", first) < ramp - 1e-12)
      ++first;
    const unsigned int last = s.n_rows() - 1;
    const auto         get  = [&](const std::string &q, const unsigned int r) {
      Tensor<1, 2> x;
      x[0] = s.get("body_0_" + q + "x", r);
      x[1] = s.get("body_0_" + q + "y", r);
      return x;
    };
    const Tensor<1, 2> d = get("c", last) - get("c", first);
    travel               = d * down;
    normal_travel        = d * normal;
    acceleration         = (get("v", last) - get("v", first)) * down /
                   (s.get("time", last) - s.get("time", first));
  }
} // namespace

int
main(int argc, char *argv[])
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log(false, 3);
  const double                             h = 5e-5, g = 10, theta = M_PI / 4;
  double                                   travel, normal_travel, a;

  run("rotate geometry", 1.5, travel, normal_travel, a);
  std::cerr << "rotate geometry mu = 1.5: drift along " << travel / h
            << " h, normal " << normal_travel / h << " h" << std::endl;
  deallog << "rotate geometry, mu = 1.5 > tan(theta):" << std::endl;
  mpmcd_tests::check("  the block stays (drift below 1% of h)",
                     std::abs(travel) < 0.01 * h &&
                       std::abs(normal_travel) < 0.01 * h);

  for (const std::string method : {"rotate geometry", "rotate gravity"})
    {
      run(method, 0.5, travel, normal_travel, a);
      const double expected = g * (std::sin(theta) - 0.5 * std::cos(theta));
      std::cerr << method << " mu = 0.5: a / (g (sin - mu cos)) - 1 = "
                << a / expected - 1 << std::endl;
      deallog << method << ", mu = 0.5 < tan(theta):" << std::endl;
      mpmcd_tests::check("  a = g (sin(theta) - mu cos(theta)) within 2%",
                         std::abs(a / expected - 1) < 0.02);
    }
}
