"""ContactWall: a stiff, damped wall for the arm's wrist centre, as a pythonfmu slave (issue 19).

This file is the FMU's source: ``hydro-pismc contact build`` (hydro_pismc.apps.contact) packages it
with pythonfmu 0.7.0 into ``ContactWall.fmu``, whose resources carry this file and pythonfmu; the
FMU imports nothing else (it runs in the importing Python process, fmpy's or libcosimpy's).

The wall is the half-space n · p < d (``normal`` n, a unit vector pointing from the wall into free
space, ``offset`` d in m; the default is a floor at z = 0.45 m in the plant's base frame: n = [0,
0, 1]). With the wrist centre at p = ``p_tip`` moving at v = ``v_tip``, the penetration is
δ = d − n · p and its rate δ̇ = −n · v. Penalty contact, no pulling:

    f_n = max(0, k δ + c δ̇) when δ > 0, else 0;     f_tip = f_n n

Sampled-data like the controller: ``fmi2DoStep(t_k, h)`` samples p_tip and v_tip at t_k and holds
f_tip over [t_k, t_k + h] (the plant holds its f_tip input over its step the same way). The
outputs are 0 until the first doStep (declared initial = exact, start 0).
"""

from __future__ import annotations

from pythonfmu import Fmi2Causality, Fmi2Initial, Fmi2Slave, Fmi2Variability, Real

AXES = (1, 2, 3)


class ContactWall(Fmi2Slave):
    author = "hydro-pismc"
    description = (
        "Penalty contact of a point (the wrist centre) with a plane wall n.p >= d: "
        "f_tip = max(0, k delta + c ddelta/dt) n while delta = d - n.p > 0, else 0; "
        "samples p_tip, v_tip at the start of each doStep and holds f_tip over the step"
    )

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        #: N/m; with c, stable under a 1e-4 s co-simulation step (hydro_pismc.apps.contact).
        self.k = 1.0e6
        #: N s/m
        self.c = 2.0e3
        self.offset = 0.45
        self.normal = [0.0, 0.0, 1.0]
        # The plant's start pose, upright: p_tip = [0, 0, l2 + l3].
        self.p_tip = [0.0, 0.0, 0.4318 + 0.4331]
        self.v_tip = [0.0, 0.0, 0.0]
        self.f_tip = [0.0, 0.0, 0.0]
        self.penetration = 0.0
        self.penetration_rate = 0.0
        self.f_normal = 0.0
        param = dict(causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed)
        # Outputs start exactly at 0 (no InitialUnknowns to declare) and are computed from the
        # first doStep on.
        out = dict(causality=Fmi2Causality.output, variability=Fmi2Variability.continuous,
                   initial=Fmi2Initial.exact)
        self.register_variable(Real("k", description="Wall stiffness k, N/m", **param))
        self.register_variable(Real("c", description="Wall damping c, N.s/m", **param))
        self.register_variable(Real("offset", description="Wall position d: free space is n.p >= d, m", **param))
        for i in AXES:
            self._vector("normal", i, "Unit normal n of the wall, pointing into free space, component {i}",
                         **param)
        for i in AXES:
            self._vector("p_tip", i, "Wrist-centre position (plant output p_tip), base frame, component {i}, m",
                         causality=Fmi2Causality.input, variability=Fmi2Variability.continuous)
        for i in AXES:
            self._vector("v_tip", i, "Wrist-centre velocity (plant output v_tip), component {i}, m/s",
                         causality=Fmi2Causality.input, variability=Fmi2Variability.continuous)
        for i in AXES:
            self._vector("f_tip", i, "Contact force on the wrist centre (plant input f_tip), component {i}, N",
                         **out)
        self.register_variable(Real("penetration", description="delta = d - n.p (positive inside the wall), m",
                                    **out))
        self.register_variable(Real("penetration_rate", description="d delta/dt = -n.v, m/s", **out))
        self.register_variable(Real("f_normal", description="Normal contact force f_n >= 0, N", **out))

    def _vector(self, name: str, i: int, description: str, **kwargs) -> None:
        vector = getattr(self, name)

        def setter(value, vector=vector, j=i - 1):
            vector[j] = float(value)

        self.register_variable(Real(f"{name}[{i}]", description=description.format(i=i),
                                    getter=lambda vector=vector, j=i - 1: vector[j], setter=setter, **kwargs))

    def _contact(self) -> None:
        n = self.normal
        delta = self.offset - sum(a * b for a, b in zip(n, self.p_tip))
        rate = -sum(a * b for a, b in zip(n, self.v_tip))
        f = max(0.0, self.k * delta + self.c * rate) if delta > 0.0 else 0.0
        self.penetration, self.penetration_rate, self.f_normal = delta, rate, f
        for j in range(3):
            self.f_tip[j] = f * n[j]

    def do_step(self, current_time: float, step_size: float) -> bool:
        self._contact()
        return True
