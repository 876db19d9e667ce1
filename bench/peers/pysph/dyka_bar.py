"""Dyka's bar (Idder & Mabssout 2015, section 4.1) with PySPH's elastic-solid
scheme in true 1D, for the side-by-side comparison in docs/performance.md.

The bar of `scenarios/dyka_bar.toml`: steel, L = 0.1333 m, N real particles at
x_i = i dx, dx = L / (N - 1); on x <= 10 dx (41 particles) or the same fraction
of the bar (other N) v = -5 m/s and sigma = 5 sqrt(rho E); free at x = 0,
fixed at x = L; to t = 1e-4 s with the time step given.

What PySPH is given, and why:
* ElasticSolidsScheme(dim=1) with its defaults (Monaghan artificial viscosity
  alpha = beta = 1, XSPH eps = 0.5; its artificial stress acts only with a
  kernel-correction spacing `wdeltap` > 0, which it leaves at -1, i.e. off), the
  cubic spline with h = 1.3 dx (PySPH's usual; --hdx), the EPEC integrator (two
  evaluations of the accelerations per step). Without the artificial viscosity
  the bar blows up.
* PySPH's gradients are not corrected: on a uniform lattice the SPH derivative
  of a linear field, sum_b dx (x_b - x_a) dW/dx_a, is 1.0224 for h = 1.3 dx (and
  exactly 1 for h = dx and 2 dx), so its waves run 2.2 % fast at every N.
* nu = 0: its stress is -p + s with p = c0^2 (rho - rho0), c0^2 = K / rho0, and
  a deviatoric rate 2 G (eps_dot - tr/3); in 1D the wave modulus is K + 4 G / 3,
  which is E only for nu = 0. The initial tension sigma0 is then p = -sigma0/3
  (through rho) and s00 = 2 sigma0 / 3.
* PySPH has no fixed-end condition for 1D solids: `HoldFixedEnd`, an equation of
  our own run after all others, sets the acceleration and the position rate of
  the particle at x = L to zero, so it stays at rest.
* The free end at x = 0 needs nothing: the particle there simply has no
  neighbours beyond it.

Prints one JSON object: particles, steps, the time of the solver loop (s), the
time per particle-step and the relative L2 error of the velocity at t_end
(eq. 35, trapezoidal weights, at the particles' initial positions) against the
exact solution by characteristics.
"""

import argparse
import json
import math
import tempfile
import time

import numpy as np
from pysph.base.kernels import CubicSpline
from pysph.base.utils import get_particle_array
from pysph.solver.application import Application
from pysph.sph.equation import Equation, Group
from pysph.sph.solid_mech.basic import (
    ElasticSolidsScheme,
    get_particle_array_elastic_dynamics,
)

LENGTH = 0.1333
RHO = 7833.0
E = 2.0e11
C = math.sqrt(E / RHO)
Z = math.sqrt(RHO * E)
V0 = -5.0
SIGMA0 = 5.0 * Z
LOADED = 0.25  # the loaded fraction of the bar: 10 dx of 40 for N = 41
T_END = 1.0e-4  # the default of --t-end


class HoldFixedEnd(Equation):
    """Holds the particles with `fixed` = 1 at rest: no acceleration, no motion."""

    def post_loop(self, d_idx, d_fixed, d_au, d_ax):
        if d_fixed[d_idx] > 0.5:
            d_au[d_idx] = 0.0
            d_ax[d_idx] = 0.0


def initial(x):
    """(sigma, v) at t = 0, strictly on either side of the jump."""
    return (SIGMA0, V0) if x < LOADED * LENGTH else (0.0, 0.0)


def right_running(x, t):
    """w = sigma - Z v, carried to the right at c; at the free end w = -z."""
    s = x - C * t
    if s >= 0.0:
        sigma, v = initial(s)
        return sigma - Z * v
    return -left_running(0.0, t - x / C)


def left_running(x, t):
    """z = sigma + Z v, carried to the left at c; at the fixed end z = w."""
    s = x + C * t
    if s <= LENGTH:
        sigma, v = initial(s)
        return sigma + Z * v
    return right_running(LENGTH, t - (LENGTH - x) / C)


def exact_velocity(x, t):
    """The exact velocity, the mean of both sides at a point on a jump (within
    1e-9 L), as tsph takes it."""
    delta = 1e-9 * LENGTH

    def v(y):
        return (left_running(y, t) - right_running(y, t)) / (2.0 * Z)

    return 0.5 * (v(x - delta) + v(x + delta))


def relative_l2(x, v, t):
    """Eq. 35 with trapezoidal weights."""
    exact = np.array([exact_velocity(xi, t) for xi in x])
    w = np.full(len(x), x[1] - x[0])
    w[0] *= 0.5
    w[-1] *= 0.5
    return math.sqrt(np.sum(w * (v - exact) ** 2) / np.sum(w * exact**2))


class DykaBar(Application):
    def __init__(self, particles, dt, hdx, t_end, output_dir):
        self.n = particles
        self.t_end = t_end
        self.fixed_dt = dt
        self.hdx = hdx
        # PySPH writes its log there even with --disable-output.
        super().__init__(fname=f"dyka_bar_{particles}", output_dir=output_dir)

    def create_particles(self):
        dx = LENGTH / (self.n - 1)
        x = np.arange(self.n) * dx
        c0 = math.sqrt(E / (3.0 * RHO))  # K = E / 3 for nu = 0
        loaded = x < LOADED * LENGTH - 1e-9 * LENGTH
        on_jump = np.abs(x - LOADED * LENGTH) <= 1e-9 * LENGTH
        share = np.where(loaded, 1.0, np.where(on_jump, 0.5, 0.0))
        sigma0 = SIGMA0 * share
        rho = RHO - sigma0 / (3.0 * c0**2)
        pa = get_particle_array_elastic_dynamics(
            name="bar",
            x=x,
            y=np.zeros_like(x),
            m=rho * dx,
            rho=rho,
            h=np.full_like(x, self.hdx * dx),
            u=V0 * share,
            constants=dict(E=E, nu=0.0, rho_ref=RHO),
        )
        pa.s00[:] = 2.0 * sigma0 / 3.0
        pa.add_property("fixed")
        pa.fixed[:] = 0.0
        pa.fixed[-1] = 1.0
        pa.u[-1] = 0.0
        pa.add_property("xinit")
        pa.xinit[:] = x
        # the pressure of the initial state (the scheme recomputes it each step)
        pa.p[:] = c0**2 * (rho - RHO)
        return [pa]

    def create_scheme(self):
        return ElasticSolidsScheme(elastic_solids=["bar"], solids=[], dim=1)

    def configure_scheme(self):
        self.scheme.configure_solver(
            kernel=CubicSpline(dim=1), dt=self.fixed_dt, tf=self.t_end, pfreq=10**9
        )

    def create_equations(self):
        equations = self.scheme.get_equations()
        equations.append(Group(equations=[HoldFixedEnd(dest="bar", sources=None)]))
        return equations


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--particles", type=int, default=41)
    parser.add_argument("--courant", type=float, default=1.0)
    parser.add_argument("--hdx", type=float, default=1.3)
    parser.add_argument("--t-end", type=float, default=T_END)
    parser.add_argument("--dump", action="store_true", help="print x, v, exact v")
    args = parser.parse_args()
    dx = LENGTH / (args.particles - 1)
    dt = args.courant * dx / C
    with tempfile.TemporaryDirectory() as output_dir:
        app = DykaBar(
            args.particles, dt, args.hdx, args.t_end, output_dir
        )
        app.setup(["--disable-output", "-q"])
        start = time.perf_counter()
        app.solver.solve(show_progress=False)
        seconds = time.perf_counter() - start
    pa = app.particles[0]
    steps = app.solver.count
    t = app.solver.t
    finite = bool(np.all(np.isfinite(pa.u)))
    error = relative_l2(pa.xinit, pa.u, t) if finite else None
    if args.dump:
        for xi, vi in zip(pa.xinit, pa.u):
            print(f"{xi:.6e} {vi:.6e} {exact_velocity(xi, t):.6e}")
    print(
        json.dumps(
            dict(
                code="pysph",
                particles=args.particles,
                courant=args.courant,
                h_over_dx=args.hdx,
                steps=steps,
                t_end=t,
                solver_seconds=seconds,
                seconds_per_particle_step=seconds / (steps * args.particles),
                l2_velocity_error=error,
            )
        )
    )


if __name__ == "__main__":
    main()
