#!/usr/bin/python3
"""Johnson's law for a 2D elastic cylinder compressed between two rigid plates.

A cylinder of radius R (per unit length, plane strain or plane stress) is
squeezed between two rigid, frictionless plates by a force per unit length F.
Johnson (Contact Mechanics, 1985, eq. 5.36) gives the approach of the two
plates, 2 d, as

    2 d = (4 F / (pi E*)) (ln(4 R / a) - 1/2),   a^2 = 4 F R / (pi E*),

where a is the contact half-width and d is the displacement of the cylinder's
centre relative to one plate (half the plates' approach).

In the dimensionless variables f = F / (pi E* R) and delta = d / R this is

    delta = f (ln(4 / f) - 1),

which increases with f up to f = 4/e^2 (delta = 4/e^2 ~ 0.54, a ~ 1.47 R,
far outside the law's small-contact validity).  johnson_force() inverts it
with a bracketed Brent root finder on ln f, so that tiny d keep full
relative accuracy.

Functions:
    e_star(E, nu, plane)          effective modulus, plane in {"stress", "strain"}
    johnson_displacement(F, R, E_star)   d(F), the closed form
    johnson_force(d, R, E_star)          F(d), by root finding (scalar or array)
    fit_linear_modulus(d, F)      E_n of the least-squares line F = (pi/4) E_n d
    brent(f, a, b)                the bracketed root finder used here

Run as a script it checks johnson_force against reference values and exits
non-zero if any is off by more than 0.5 %:  /usr/bin/python3 scripts/johnson.py
"""

import math
import sys

import numpy as np

# Largest dimensionless force on the increasing branch of delta(f), and the
# largest displacement Johnson's law can give.
F_DIMLESS_MAX = 4.0 / math.e**2
DELTA_MAX = F_DIMLESS_MAX


def e_star(E, nu, plane):
    """Effective modulus E*: E/(1-nu^2) in plane strain, E in plane stress."""
    if not -1.0 < nu < 0.5:
        raise ValueError("Poisson's ratio nu=%r outside (-1, 0.5)" % (nu,))
    if plane == "strain":
        return E / (1.0 - nu * nu)
    if plane == "stress":
        return float(E)
    raise ValueError('plane must be "stress" or "strain", not %r' % (plane,))


def brent(func, a, b, xtol=1e-14, maxiter=200):
    """Root of func in [a, b] by Brent's method.

    func(a) and func(b) must have opposite signs (or one of them be zero).
    Combines inverse quadratic interpolation, the secant step and bisection,
    so it always converges, at worst as fast as bisection.  Converges when
    the bracket is narrower than about 2 (eps |x| + xtol/2).
    """
    eps = sys.float_info.epsilon
    fa = func(a)
    fb = func(b)
    if fa == 0.0:
        return a
    if fb == 0.0:
        return b
    if (fa > 0.0) == (fb > 0.0):
        raise ValueError("brent: root not bracketed: f(%g)=%g, f(%g)=%g"
                         % (a, fa, b, fb))
    # b is the best estimate, c the other end of the bracket, a the previous b.
    c, fc = a, fa
    step = prev_step = b - a
    for _ in range(maxiter):
        if (fb > 0.0) == (fc > 0.0):
            c, fc = a, fa
            step = prev_step = b - a
        if abs(fc) < abs(fb):
            a, fa = b, fb
            b, fb = c, fc
            c, fc = a, fa
        tol = 2.0 * eps * abs(b) + 0.5 * xtol
        half = 0.5 * (c - b)
        if abs(half) <= tol or fb == 0.0:
            return b
        if abs(prev_step) >= tol and abs(fa) > abs(fb):
            s = fb / fa
            if a == c:
                # secant step
                p = 2.0 * half * s
                q = 1.0 - s
            else:
                # inverse quadratic interpolation through a, b, c
                qa = fa / fc
                r = fb / fc
                p = s * (2.0 * half * qa * (qa - r) - (b - a) * (r - 1.0))
                q = (qa - 1.0) * (r - 1.0) * (s - 1.0)
            if p > 0.0:
                q = -q
            else:
                p = -p
            # accept the interpolated step only if it stays well inside the
            # bracket and shrinks fast enough, else bisect
            if 2.0 * p < min(3.0 * half * q - abs(tol * q), abs(prev_step * q)):
                prev_step = step
                step = p / q
            else:
                step = prev_step = half
        else:
            step = prev_step = half
        a, fa = b, fb
        b += step if abs(step) > tol else math.copysign(tol, half)
        fb = func(b)
    raise RuntimeError("brent: no convergence in %d iterations" % maxiter)


def _delta_of_f(f):
    """Dimensionless Johnson law: d/R as a function of F/(pi E* R)."""
    return f * (math.log(4.0 / f) - 1.0)


def johnson_displacement(F, R, E_star):
    """d (half the plates' approach) for a force per unit length F >= 0."""
    f = F / (math.pi * E_star * R)
    if f < 0.0:
        raise ValueError("johnson_displacement: negative force %r" % (F,))
    if f == 0.0:
        return 0.0
    if f > F_DIMLESS_MAX:
        raise ValueError("johnson_displacement: F=%g beyond the law's "
                         "increasing branch (F <= %g)"
                         % (F, F_DIMLESS_MAX * math.pi * E_star * R))
    return R * _delta_of_f(f)


def _johnson_force_scalar(d, R, E_star):
    delta = d / R
    if delta <= 0.0:
        # no compression, no contact force
        return 0.0
    if delta > DELTA_MAX:
        raise ValueError("johnson_force: d/R=%g beyond Johnson's law's "
                         "range d/R <= 4/e^2 = %.4f" % (delta, DELTA_MAX))
    if delta == DELTA_MAX:
        return F_DIMLESS_MAX * math.pi * E_star * R

    # Solve delta = f (ln 4 - ln f - 1) for x = ln f.  Since ln(4/f) - 1 >= 1
    # on the branch, f <= delta: x = ln(delta) is an upper bracket end (there
    # the residual delta (ln(4/delta) - 2) >= 0); walk down for the lower one.
    def residual(x):
        return math.exp(x) * (math.log(4.0) - x - 1.0) - delta

    x_hi = min(math.log(delta), math.log(F_DIMLESS_MAX))
    x_lo = x_hi - 10.0
    while residual(x_lo) > 0.0:
        x_lo -= 10.0
    x = brent(residual, x_lo, x_hi, xtol=1e-15)
    return math.exp(x) * math.pi * E_star * R


def johnson_force(d, R, E_star):
    """Force per unit length F(d) from Johnson's law.

    d is the centre's displacement relative to one plate (half the plates'
    approach), R the radius, E_star the effective modulus (see e_star()).
    d may be a scalar (returns a float) or array-like (returns a numpy array
    of the same shape).  F = 0 for d <= 0; d > 0.54 R raises ValueError.
    """
    if np.ndim(d) == 0:
        return _johnson_force_scalar(float(d), R, E_star)
    d = np.asarray(d, dtype=float)
    F = np.empty_like(d)
    for i, di in np.ndenumerate(d):
        F[i] = _johnson_force_scalar(float(di), R, E_star)
    return F


def fit_linear_modulus(d, F):
    """E_n of the least-squares line F = (pi/4) E_n d through the origin."""
    d = np.asarray(d, dtype=float)
    F = np.asarray(F, dtype=float)
    dd = float(np.dot(d, d))
    if dd == 0.0:
        raise ValueError("fit_linear_modulus: all d are zero")
    return 4.0 / math.pi * float(np.dot(d, F)) / dd


def _self_check():
    R, E, nu = 0.5e-3, 10e6, 0.45
    d_over_R = [0.002, 0.005, 0.01, 0.02]
    expected = {"strain": [4.49, 12.74, 28.42, 64.40],
                "stress": [3.58, 10.16, 22.66, 51.36]}
    ok = True
    print("Johnson's law, R = %g m, E = %g Pa, nu = %g" % (R, E, nu))
    for plane in ("strain", "stress"):
        Es = e_star(E, nu, plane)
        print("plane %s: E* = %.6g Pa" % (plane, Es))
        print("  %8s %12s %12s %10s %s" % ("d/R", "F [N/m]", "expected",
                                            "rel.err", ""))
        F = johnson_force(np.array(d_over_R) * R, R, Es)
        for dr, Fi, Fe in zip(d_over_R, F, expected[plane]):
            rel = (Fi - Fe) / Fe
            good = abs(rel) <= 5e-3
            # the root must reproduce d through the closed form
            back = johnson_displacement(Fi, R, Es) / R
            good = good and abs(back - dr) <= 1e-12 * dr
            ok = ok and good
            print("  %8.3f %12.4f %12.2f %+10.2e %s"
                  % (dr, Fi, Fe, rel, "ok" if good else "FAILED"))
    print("johnson.py self-check: %s" % ("ok" if ok else "FAILED"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(_self_check())
