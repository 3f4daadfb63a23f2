"""Shared test helpers (importable from every test module: pytest puts tests/ on the path)."""

import openmdao.api as om


def component_problem(comp, **values):
    """A run problem around one component (promoted I/O, complex step allocated)."""
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("c", comp, promotes=["*"])
    prob.setup(force_alloc_complex=True)
    for k, v in values.items():
        prob.set_val(k, v)
    prob.run_model()
    return prob
