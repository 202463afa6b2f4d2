"""Dynamic identification from a robot's measured log (course section 1.4.6, eq. [140];
Gautier & Khalil; Khalil & Dombre, *Modeling, Identification and Control of Robots*, ch. 12).

One module per step, in the order data flows:

- :mod:`.log`: read and validate ``LOG.csv`` / ``LOG.npz``;
- :mod:`.signals`: rebuild a uniform time base, zero-phase filtering, derivatives, parallel
  decimation;
- :mod:`.model`: the identification model Gamma = W chi (the generated regressor of every
  base parameter, plus a torque offset per joint) and the grouping relations chi = K phi;
- :mod:`.estimate`: weighted least squares with standard deviations (Gautier);
- :mod:`.consistent`: physically consistent standard parameters (pseudo-inertia LMIs of
  Wensing, Kim & Slotine 2017) as a semidefinite program;
- :mod:`.excite`: periodic Fourier-series exciting trajectories (Swevers et al. 1997);
- :mod:`.output`: ``identified.yaml``, the identified robot table, ``summary.json`` and the
  report.

Needs scipy (and cvxpy for ``--consistent``): ``pip install 'symgen[ident]'``.
"""
