// Walls without a Simulator, with a ContactSet made by hand (ContactPoint::
// set() and add(), forces() and impulses() set):
//  * force(): minus the sum of fn n + ft t over the wall's contacts, with
//    the start impulses over dt added to fn and ft; no force from a
//    body-body contact or from the contacts of other walls; forces only
//    when the forces vector has 2 entries per contact, impulses only when
//    theirs has (1e-14 relative);
//  * move() of a velocity-controlled wall: the point at t = 0 plus time
//    times the velocity, exactly (not accumulated over the steps);
//  * a stress-controlled wall: starts at its maximum speed along the
//    normal, moves by dt times its velocity, and its servo then sets the
//    speed max_speed (target - stress)/target from the compressive stress
//    -(force . n)/box width of the step: 0.9 max speed at a tenth of the
//    target, zero at the target, clamped to -max speed at five times the
//    target and to +max speed without contacts;
//  * box_width() and box_height() of the 'Box/Walls' scene, the height as
//    the walls move, and initial_box_height().

#include <mpmcd/contact/contact_set.h>
#include <mpmcd/contact/walls.h>
#include <mpmcd/scene/parameters.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/numbers.h>

#include <cmath>
#include <string>
#include <vector>

#include "component_tests.h"

using namespace dealii;
using component_tests::check;
using component_tests::relative_difference;

namespace
{
  constexpr int dim = 2;

  const char *scene = R"(
subsection Grid
  set Cell size    = 1e-4
  set Lower corner = -3e-4, -3e-4
  set Upper corner = 5.3e-3, 6.6e-3
end
subsection Bodies
  subsection Body 0
    set Shape  = disk
    set Center = 2.5e-3, 2.5e-3
    set Radius = 1e-3
  end
end
subsection Walls
  set Names = left, right, bottom, top
  subsection left
    set Point  = 0, 0
    set Normal = 1, 0
  end
  subsection right
    set Point  = 5e-3, 0
    set Normal = -1, 0
  end
  subsection bottom
    set Point    = 0, 0
    set Normal   = 0, 1
    set Velocity = 0.1, 0.3
  end
  subsection top
    set Point         = 0, 6e-3
    set Normal        = 0, -1
    set Control       = stress
    set Target stress = 1e4
    set Maximum speed = 2
  end
end
subsection Box
  set Walls = left, right, bottom, top
end
subsection Output
  set Interval = 0
end
)";

  constexpr unsigned int left = 0, right = 1, bottom = 2, top = 3;
  constexpr double       dt = 1e-6;

  // A contact of body 0 on wall @p w (invalid: on body 1) at @p x with
  // normal @p n.
  mpmcd::ContactPoint<dim>
  contact(const unsigned int    w,
          const Point<dim>     &x,
          const Tensor<1, dim> &n,
          const unsigned int    node)
  {
    mpmcd::ContactPoint<dim> c;
    const bool               wall = w != numbers::invalid_unsigned_int;
    c.set(0,
          wall ? numbers::invalid_unsigned_int : 1,
          w,
          x,
          n,
          0,
          0,
          {0, wall ? w : 1, node});
    return c;
  }

  // Two contacts on the bottom, one on the top with the normal force
  // @p top_fn (plus an impulse of @p top_impulse), one between two bodies.
  void
  make_contacts(mpmcd::ContactSet<dim> &contacts,
                const double            top_fn,
                const double            top_impulse)
  {
    contacts.clear();
    contacts.add(
      contact(bottom, Point<dim>(1e-3, 0), Tensor<1, dim>({0., 1.}), 10));
    contacts.add(
      contact(bottom, Point<dim>(2e-3, 0), Tensor<1, dim>({0., 1.}), 20));
    contacts.add(
      contact(top, Point<dim>(2e-3, 6e-3), Tensor<1, dim>({0., -1.}), 30));
    contacts.add(contact(numbers::invalid_unsigned_int,
                         Point<dim>(2e-3, 3e-3),
                         Tensor<1, dim>({0.6, 0.8}),
                         40));
    Vector<double> &f = contacts.forces();
    f.reinit(2 * contacts.n_contacts());
    f[0]              = 3;      // bottom, normal
    f[1]              = 0.5;    // bottom, tangential
    f[2]              = 1;      // bottom
    f[3]              = -0.2;   // bottom
    f[4]              = top_fn; // top
    f[5]              = 0;      // top
    f[6]              = 100;    // body-body: on no wall
    f[7]              = 70;
    Vector<double> &J = contacts.impulses();
    J.reinit(2 * contacts.n_contacts());
    J[0] = 2e-6;
    J[1] = -1e-7;
    J[4] = top_impulse;
    J[6] = 1e-3;
  }

  // @p v with components below 1e-12 of its norm (round-off) set to 0, for
  // the output.
  Tensor<1, dim>
  clean(Tensor<1, dim> v)
  {
    const double scale = v.norm();
    for (unsigned int d = 0; d < dim; ++d)
      if (std::abs(v[d]) <= 1e-12 * std::max(scale, 1.))
        v[d] = 0;
    return v;
  }

  bool
  close(const Tensor<1, dim> &a, const Tensor<1, dim> &b)
  {
    return (a - b).norm() <= 1e-14 * b.norm();
  }
} // namespace



int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  component_tests::Log             log;

  ParameterHandler       prm;
  mpmcd::Parameters<dim> parameters;
  component_tests::read_scene<dim>(scene, prm, parameters);

  deallog << "The box" << std::endl;
  {
    const mpmcd::Walls<dim> walls(parameters);
    deallog << "walls " << walls.n_walls() << ", width " << walls.box_width()
            << ", height " << walls.box_height() << std::endl;
    check("box width 5e-3, height 6e-3 (1e-15 relative), initial height 6e-3",
          walls.n_walls() == 4 &&
            relative_difference(walls.box_width(), 5e-3) < 1e-15 &&
            relative_difference(walls.box_height(), 6e-3) < 1e-15 &&
            walls.initial_box_height() == walls.box_height());
    check("walls start at their points; the stress wall at its maximum "
          "speed along its normal, the others at their velocity",
          walls.state(top).point == Point<dim>(0, 6e-3) &&
            walls.state(top).velocity == Tensor<1, dim>({0., -2.}) &&
            walls.state(bottom).velocity == Tensor<1, dim>({0.1, 0.3}) &&
            walls.state(left).velocity == Tensor<1, dim>());
  }

  deallog << "The force on a wall" << std::endl;
  {
    const mpmcd::Walls<dim> walls(parameters);
    mpmcd::ContactSet<dim>  contacts;
    make_contacts(contacts, 4, 1e-6);
    // Bottom (t = (-1, 0)): -(5 n + 0.4 t) - (1 n - 0.2 t) = (0.2, -6).
    // Top (n = (0, -1)): -(4 + 1) n = (0, 5).
    const Tensor<1, dim> f_bottom = walls.force(bottom, contacts, dt);
    const Tensor<1, dim> f_top    = walls.force(top, contacts, dt);
    deallog << "bottom " << clean(f_bottom) << ", top " << clean(f_top)
            << ", left " << clean(walls.force(left, contacts, dt)) << std::endl;
    check("the tangent is the normal turned by +90 degrees",
          contacts[0].tangent == Tensor<1, dim>({-1., 0.}) &&
            contacts[2].tangent == Tensor<1, dim>({1., 0.}));
    check("bottom: -(fn + Jn/dt) n - (ft + Jt/dt) t summed = (0.2, -6)",
          close(f_bottom, Tensor<1, dim>({0.2, -6.})));
    check("top: (0, 5), the bodies push it against its normal",
          close(f_top, Tensor<1, dim>({0., 5.})) &&
            f_top * parameters.walls[top].normal < 0);
    check("no force on the walls without contacts (left, right)",
          walls.force(left, contacts, dt).norm() == 0 &&
            walls.force(right, contacts, dt).norm() == 0);

    contacts.impulses().reinit(0);
    check("without impulses: the forces alone, (0.3, -4) and (0, 4)",
          close(walls.force(bottom, contacts, dt),
                Tensor<1, dim>({0.3, -4.})) &&
            close(walls.force(top, contacts, dt), Tensor<1, dim>({0., 4.})));
    contacts.forces().reinit(3);
    check("forces not of 2 per contact: no force",
          walls.force(bottom, contacts, dt).norm() == 0);
  }

  deallog << "Moving walls" << std::endl;
  {
    mpmcd::Walls<dim>      walls(parameters);
    mpmcd::ContactSet<dim> contacts;
    // A tenth of the target stress on the top wall: 5 N/m over 5e-3 m.
    make_contacts(contacts, 4, 1e-6);
    const Point<dim>     top_0    = walls.state(top).point;
    const Point<dim>     bottom_0 = parameters.walls[bottom].point;
    const Tensor<1, dim> v_bottom = parameters.walls[bottom].velocity;
    const Tensor<1, dim> n_top    = parameters.walls[top].normal;
    const double         v_max    = parameters.walls[top].max_speed;

    // Step 1: the top wall moves at -2 m/s along y; a tenth of the target
    // stress: the servo sets 0.9 of the maximum speed.
    walls.move(dt, dt, contacts);
    const Point<dim>     top_1 = walls.state(top).point;
    const Tensor<1, dim> v_1   = walls.state(top).velocity;
    deallog << "after step 1: top at " << top_1 << ", velocity " << clean(v_1)
            << std::endl;
    check("velocity wall after 1 step: point + t v exactly",
          walls.state(bottom).point == bottom_0 + dt * v_bottom);
    check("stress wall moved by dt times its maximum speed along n",
          walls.state(top).point == top_0 + dt * (v_max * n_top));
    check("a tenth of the target stress: speed 0.9 max along n (1e-14)",
          close(v_1, 0.9 * v_max * n_top));

    // Step 2: at the target stress: 50 N/m over 5e-3 m = 1e4 Pa.
    make_contacts(contacts, 50, 0);
    walls.move(2 * dt, dt, contacts);
    const Tensor<1, dim> v_2 = walls.state(top).velocity;
    deallog << "after step 2: velocity " << clean(v_2) << std::endl;
    check("stress wall moved by dt times its servo velocity (1e-15 of a "
          "step)",
          (walls.state(top).point - (top_1 + dt * v_1)).norm() <
            1e-15 * v_max * dt);
    check("at the target stress: the servo stops (1e-12 max speed)",
          v_2.norm() < 1e-12 * v_max);

    // Step 3: five times the target: clamped to the maximum speed back.
    make_contacts(contacts, 250, 0);
    const Point<dim> top_2 = walls.state(top).point;
    walls.move(3 * dt, dt, contacts);
    const Tensor<1, dim> v_3 = walls.state(top).velocity;
    deallog << "after step 3: velocity " << clean(v_3) << std::endl;
    check("stopped wall stays: point unchanged (1e-15 of a step)",
          (walls.state(top).point - top_2).norm() < 1e-15 * v_max * dt);
    check("five times the target: clamped to -max speed along n (backs off)",
          close(v_3, -v_max * n_top));

    // Step 4: no contacts: clamped to +max speed.
    const mpmcd::ContactSet<dim> none;
    walls.move(4 * dt, dt, none);
    const Tensor<1, dim> v_4 = walls.state(top).velocity;
    deallog << "after step 4: velocity " << clean(v_4) << std::endl;
    check("no contacts: +max speed along n", close(v_4, v_max * n_top));
    check("velocity wall after 4 steps: point + 4 dt v exactly (not "
          "accumulated)",
          walls.state(bottom).point == bottom_0 + (4 * dt) * v_bottom &&
            walls.state(bottom).velocity == v_bottom);
    check("left and right walls at rest: box width unchanged (exact)",
          walls.box_width() == 5e-3);
    const double height =
      walls.state(top).point[1] - walls.state(bottom).point[1];
    deallog << "box height " << walls.box_height() << std::endl;
    check("box height = top - bottom along the bottom's normal (1e-15), "
          "initial height kept",
          relative_difference(walls.box_height(), height) < 1e-15 &&
            relative_difference(walls.initial_box_height(), 6e-3) < 1e-15);
  }
}
