"""Per-robot results that several models share, computed once per build and handed to the
model builders explicitly (as Pinocchio keeps a model's derived quantities in its Data):

- ``base``: the base inertial parameters (``symgen.models.base_parameters``);
- ``closure``: a closed structure's loops (``symgen.multibody.loops``) and their solution, and
  ``closed_base``: its base parameters;
- ``coupled_base``: the base parameters of a robot with mimic joints (``models.coupled``);
- ``gyro``: the form of the gyroscopic term w x (J w) that makes this robot's IDM cheapest
  (``dynamics.best_idm``), used by every Newton-Euler based model, and ``idm``: that IDM,
  already optimized, which the ``idm`` model takes as it is.

Each is computed on first use; a parallel build computes the base parameters and the
gyroscopic choice as tasks of their own (``codegen.build_models``), fills them in here and
sends each later task what it uses. The numerical base parameters evaluate generated
code: ``evaluate(robot, programs)`` returns the programs as Python functions; the caller
(``codegen``) supplies it, since models do not print."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from ..multibody.robot import Robot
from ..symbolic.program import Packed
from .base_parameters import BaseParameters
from .base_parameters import compute as compute_base


@dataclass
class RobotData:
    robot: Robot
    evaluate: Callable | None = None  # (robot, programs) -> their generated Python functions
    _base: BaseParameters | None = None
    _gyro: str | None = None
    # the optimized IDM of the chosen form: a Program, or a Packed one (a parallel build)
    _idm: object | None = None
    _closure: object | None = None
    _closed_base: object | None = None
    _floating_base: object | None = None
    _parallel: object | None = None
    _coupled_base: object | None = None

    @property
    def base(self) -> BaseParameters:
        if self._base is None:
            self._base = compute_base(self.robot)
        return self._base

    @property
    def gyro(self) -> str:
        if self._gyro is None:
            from .dynamics import best_idm

            self._gyro, self._idm = best_idm(self.robot, self.base)
        return self._gyro

    @property
    def idm(self):
        """The optimized IDM in the base parameters, in the chosen form (``gyro``)."""
        if self._idm is None:
            self.gyro  # noqa: B018 (chooses the form and keeps its IDM)
        if isinstance(self._idm, Packed):
            self._idm = self._idm.unpack()
        return self._idm

    @property
    def parallel(self):
        """A parallel robot's structure (``symgen.multibody.parallel``)."""
        if self._parallel is None:
            from ..multibody.parallel import analyze

            self._parallel = analyze(self.robot)
        return self._parallel

    @property
    def closure(self):
        """A closed structure's loops and the plan of their solution (closed forms, the
        generated Gauss-Newton; ``closed_loop.Closure``; a parallel robot's through its
        platform, ``parallel_closure.ParallelClosure``)."""
        if self._closure is None and self.robot.parallel:
            from .parallel_closure import ParallelClosure

            self._closure = ParallelClosure(self.parallel)
        if self._closure is None:
            from ..multibody.loops import analyze
            from .closed_loop import Closure

            self._closure = Closure(analyze(self.robot))
        return self._closure

    def closed_base(self, regressor, rates):
        """A closed structure's base parameters (``numeric_base_parameters``), from its
        regressor in the tree's base parameters and its loop rates (unoptimized
        programs, optimized here once)."""
        if self._closed_base is None:
            from ..numerics.base_parameters import closed
            from ..symbolic.passes import optimize

            ns = self._evaluate([optimize(rates), optimize(regressor)])
            self._closed_base = closed(self.closure, ns, self.base)
        return self._closed_base

    def parallel_base(self, regressor):
        """A parallel robot's closed-structure base parameters (``numeric_base_parameters``),
        from its regressor in platform coordinates with a column per tree base parameter
        (unoptimized, optimized here once), on poses around the reference."""
        if self._closed_base is None:
            from ..numerics.base_parameters import parallel
            from ..symbolic.passes import optimize

            ns = self._evaluate([optimize(regressor)])
            self._closed_base = parallel(self.parallel, ns, self.base)
        return self._closed_base

    def floating_base(self, regressor):
        """A floating-base robot's base parameters (``numeric_base_parameters``), from its
        full regressor (unoptimized, optimized here once)."""
        if self._floating_base is None:
            from ..multibody.robot import unknown_inertia
            from ..numerics.base_parameters import floating
            from ..symbolic.passes import optimize
            from .floating import standard_symbols

            names = [s.name for s in standard_symbols(unknown_inertia(self.robot))]
            self._floating_base = floating(self.robot, self._evaluate([optimize(regressor)]),
                                           names)
        return self._floating_base

    def coupled_base(self, regressor):
        """A robot with mimic joints: its base parameters (``numeric_base_parameters``),
        from its projected regressor G' Phi in the tree's base parameters (unoptimized,
        optimized here once)."""
        if self._coupled_base is None:
            from ..numerics.base_parameters import coupled
            from ..symbolic.passes import optimize

            names = [s.name for s in self.base.symbols]
            self._coupled_base = coupled(self.robot, self._evaluate([optimize(regressor)]),
                                         names)
        return self._coupled_base

    def _evaluate(self, programs) -> dict:
        if self.evaluate is None:
            raise RuntimeError("the numerical base parameters need RobotData.evaluate "
                               "(codegen.build_models supplies it)")
        return self.evaluate(self.robot, programs)
