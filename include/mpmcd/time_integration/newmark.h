#ifndef mpmcd_time_integration_newmark_h
#define mpmcd_time_integration_newmark_h

namespace mpmcd
{
  /**
   * The trapezoidal rule (Newmark with beta = 1/4, gamma = 1/2) of the
   * implicit MPM, in the displacement u over a step of size dt from the
   * start velocity v and acceleration a: the only place its relations are
   * written. Every function is a scalar relation, applied per degree of
   * freedom (nodal, rigid or point), and keeps the order of operations of
   * the formula it states (results identical to the bit wherever used).
   */
  namespace Newmark
  {
    /**
     * The predictor u = dt v + dt^2/4 a: the trapezoidal displacement
     * dt v + dt^2/4 (a + a_new) with a zero end acceleration a_new.
     */
    inline double
    predicted_displacement(const double dt, const double v, const double a)
    {
      return dt * v + dt * dt / 4 * a;
    }

    /**
     * The factor 4/dt^2 of the mass in the tangent K = K_material + 4/dt^2 M
     * (d a / d u).
     */
    inline double
    mass_factor(const double dt)
    {
      return 4 / (dt * dt);
    }

    /**
     * The inverse dt^2/(4 m) of the tangent 4/dt^2 m of a mass m alone (a
     * rigid body's coordinate).
     */
    inline double
    inverse_mass_tangent(const double dt, const double m)
    {
      return dt * dt / 4 / m;
    }

    /**
     * The end-of-step acceleration a(u) = 4/dt^2 u - 4/dt v - a.
     */
    inline double
    end_acceleration(const double dt,
                     const double u,
                     const double v,
                     const double a)
    {
      return 4 / (dt * dt) * u - 4 / dt * v - a;
    }

    /**
     * The end-of-step velocity v(u) = 2/dt u - v.
     */
    inline double
    end_velocity(const double dt, const double u, const double v)
    {
      return 2 / dt * u - v;
    }

    /**
     * The factor 2/dt of the end velocity's change by a change of u (the
     * velocity response of the contact compliance, G = 2/dt H K^-1 H^T).
     */
    inline double
    velocity_factor(const double dt)
    {
      return 2 / dt;
    }

    /**
     * A material point's velocity change over the step from the sum of its
     * start and end accelerations @p a_sum: dt/2 (a + a_new).
     */
    inline double
    velocity_change(const double dt, const double a_sum)
    {
      return dt / 2 * a_sum;
    }
  } // namespace Newmark
} // namespace mpmcd

#endif
