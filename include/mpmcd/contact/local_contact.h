#ifndef mpmcd_contact_local_contact_h
#define mpmcd_contact_local_contact_h

namespace mpmcd
{
  /**
   * Solve one contact's Signorini-Coulomb problem exactly for the 2x2 block
   * @p g (g[0] = G_nn, g[1] = G_nt, g[2] = G_tt) given the velocity
   * @p w_n, @p w_t that the other contacts and the free motion produce.
   * Returns the force (f_n, f_t) in @p f.
   */
  void
  solve_local_contact(const double g[3],
                      const double w_n,
                      const double w_t,
                      const double lower_bound,
                      const double friction,
                      double       f[2]);

  /**
   * Solve one contact's Signorini-Coulomb problem in 3D for the 3x3 block
   * @p g (row-major, g[3 r2 + r] = G(r2, r); 0 the normal, 1 and 2 the
   * tangents) given the velocity @p w that the other contacts and the free
   * motion produce: open if w_n is not below the bound; sticking if the
   * force that stops the contact (v_n at the bound, v_t = 0) lies in the
   * cone |f_t| <= mu f_n; otherwise sliding, f_t = mu f_n s with the slip
   * v_t opposite to the unit vector s, found by a fixed-point iteration on
   * s (from the direction the sticking force wanted) and, if that does not
   * settle within 50 iterations or meets no positive normal force, by the
   * secant method on the angle of s from the fixed point's last direction
   * (accepted if it settles, to 1e-14, on an admissible zero within a
   * quarter turn) and otherwise by bisection on the angle of s bracketed
   * on 360 angles; where no state is admissible (strong
   * normal-tangential coupling with a large mu), the force is zero, as in
   * 2D. Returns the force (f_n, f_t1, f_t2) in @p f.
   */
  void
  solve_local_contact_3d(const double g[9],
                         const double w[3],
                         const double lower_bound,
                         const double friction,
                         double       f[3]);
} // namespace mpmcd

#endif
