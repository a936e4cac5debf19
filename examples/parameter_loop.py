"""A parameter loop: the contact stiffness k of the paper's law 20 % below and above its value,
each walk 3 s, its speed and heading compared.  One Walk is made and varied, so the model is
compiled once."""

from dataclasses import replace

import gaitsim

walk = gaitsim.Walk()
for factor in (0.8, 1.0, 1.2):
    params = walk.params
    k = params.contact.k * factor
    varied = walk.varied(replace(params, contact=replace(params.contact, k=k)))
    s = varied.run(3.0).summary()
    print(f"k = {k:8.0f} N/m: {s['status']}, speed {s['mean_speed_m_per_s']:.3f} m/s, "
          f"heading drift {s['heading_drift_deg']:+.2f} deg")
