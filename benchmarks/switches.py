"""Measurement: how many of the default walk's steps each non-smooth moment of the right-hand
side costs (issue 15: would locating them, by root-finding and a restart, pay?).

A variant replaces kinks by smooth curves of a small width, compiles into a cache of its own
(the law is changed by replacing functions before the model is built, which the compile
cache's key cannot see) and walks the default 10 s walk, best of 3:
- none: gaitsim as it is;
- onset: each contact point's force at touch-down, k p for p > 0 (slope k from 0), through a
  softplus of width EPS_P [m] (default 5e-5);
- clip: the paper's MAX(0, .) of the normal force through a softplus of width EPS_F [N] (1);
- both: the two;
- weights: the support weights' cubic smoothstep (C1 at its ends) by the quintic one (C2);
- all: both and weights.
The steps a variant saves bound what locating that kink could save.  This changes the paper's
law: it measures, it is not a mode of gaitsim.

    python benchmarks/switches.py VARIANT      (EPS_P=5e-4 EPS_F=10 for wider curves)
"""
import os, sys, tempfile, time
import casadi as ca
variant = sys.argv[1]
os.environ["GAITSIM_CACHE"] = tempfile.mkdtemp(prefix=f"smooth_{variant}_")
import gaitsim
from gaitsim import contact
from gaitsim.control import phases

EPS_P, EPS_F = float(os.environ.get("EPS_P", 5e-5)), float(os.environ.get("EPS_F", 1.0))  # m, N
def softplus(x, eps):
    return eps * ca.log1p(ca.exp(-ca.fabs(x) / eps)) + ca.fmax(x, 0.0)

orig = contact.normal_force
def smooth_onset(dz, vz, k, cmax, h):
    p = softplus(-dz, EPS_P)
    return ca.fmax(0.0, k * p - contact.damping(p, cmax, h) * vz)
def smooth_clip(dz, vz, k, cmax, h):
    p = ca.fmax(0.0, -dz)
    fz = softplus(-k * dz - contact.damping(p, cmax, h) * vz, EPS_F)
    return ca.if_else(dz < 0.0, fz, 0.0)
def smooth_both(dz, vz, k, cmax, h):
    p = softplus(-dz, EPS_P)
    return softplus(k * p - contact.damping(p, cmax, h) * vz, EPS_F)
def smoother_weight(fz, f_off=phases.F_OFF, f_on=phases.F_ON):
    s = ca.fmin(1.0, ca.fmax(0.0, (fz - f_off) / (f_on - f_off)))
    return s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)

if variant in ("onset", "clip", "both"):
    contact.normal_force = {"onset": smooth_onset, "clip": smooth_clip, "both": smooth_both}[variant]
if variant in ("weights", "all"):
    import gaitsim.dynamics.equations as eq
    eq.support_weight = smoother_weight
    phases.support_weight = smoother_weight
if variant == "all":
    contact.normal_force = smooth_both
w = gaitsim.Walk()
w.compiled
w.run(0.1)
best = None
for _ in range(3):
    t = time.perf_counter(); r = w.run(10.0); wall = time.perf_counter() - t
    best = wall if best is None else min(best, wall)
s = r.solver_stats
print(f"{variant:8s} {r.status} {best:.3f} s, {s['nsteps']} steps, {s['n_call_jacF']} Jacobians, "
      f"{s['netfails']} error-test failures, {s['nncfails']} Newton failures; fz peak {r.grf[:, :, 2].max():.1f} N",
      flush=True)
