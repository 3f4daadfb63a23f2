"""The ``[doe]`` section of a mission case: its schema, generators and surrogates.

Read by ``t2t doe`` (:func:`t2t_mdao.studies.doe.doe_settings`, which adds the checks that
need the case: each factor a numeric field of the case, its bounds inside that field's
allowed range, every point a valid case); here so that the configuration layer, which
documents every case field (``docs/case-reference.md``), knows them.

A factor is a number the case file sets, named by its dotted path, with the range the
design spans::

    [doe.factors]
    "vehicle.m_empty_payload_kg" = { lower = 85000.0, upper = 99000.0 }
    "engine.parameters.T4_max" = { lower = 1700.0, upper = 1800.0, levels = 3 }
    "thermal.parameters.ftms.fuel.T_limit" = { values = [340.0, 350.0, 360.0] }
    "hx.sizes.3.L_m" = { lower = 0.2, upper = 0.4 }

Each factor's table holds the keys of :data:`FACTOR_SCHEMA`. A nested table
(``[doe.factors.vehicle]`` with ``m_empty_payload_kg = { ... }``, or an unquoted dotted key)
names the same factor.
"""

from t2t_mdao.config.casefile import Field

#: The design generators: OpenMDAO's full factorial and Latin hypercube, or the points of a
#: CSV table.
GENERATORS = ("full_factorial", "latin_hypercube", "csv")
#: Latin-hypercube criteria (pyDOE's, through ``om.LatinHypercubeGenerator``); "none" draws
#: one random hypercube.
LHS_CRITERIA = ("none", "center", "maximin", "centermaximin", "correlation")
#: Surrogates fitted to the responses: ``om.KrigingSurrogate``, ``om.ResponseSurface``
#: (quadratic) or none.
SURROGATES = ("kriging", "response_surface", "none")
#: What each point's folder ``points/<index>/`` holds: its ``summary.json`` only, or all
#: that ``t2t run`` writes (recorder, N2, plots, report).
POINT_FILES = ("summary", "all")
#: Responses of a DOE that names none: the mission fuel and the total exergy destroyed.
DEFAULT_RESPONSES = ["fuel_total_kg", "exergy_destroyed_GJ.total"]

#: Schema of one factor's table in ``[doe.factors]``: a range (``lower``, ``upper``; the
#: full factorial's ``levels``), or a list of ``values``. The numbers are checked against the
#: factor's own allowed range by :func:`t2t_mdao.studies.doe.doe_settings`.
FACTOR_SCHEMA = {
    "lower": Field(float, None, doc="lower bound of the factor, in the units of its field"),
    "upper": Field(float, None, doc="upper bound of the factor (> lower)"),
    "levels": Field(int, 0, lo=0, hi=100,
                    doc="full factorial: levels of this factor, evenly spaced from lower to "
                        "upper, both included (0: doe.levels)"),
    "values": Field(list, [], item=float,
                    doc="the factor's levels themselves, instead of lower and upper: the full "
                        "factorial takes each, the Latin hypercube one per equal share of its "
                        "samples, a CSV point one of them"),
}

#: Case-file schema of the ``[doe]`` section.
DOE_SCHEMA = {
    "factors": Field(dict, {},
                     doc="the factors: keys the dotted names of numeric case fields "
                         "(vehicle.m_empty_payload_kg, engine.parameters.T4_max, "
                         "thermal.parameters.ftms.fuel.T_limit, ...; integer fields are "
                         "rounded) or of an exchanger's design in hx.sizes "
                         "(hx.sizes.<id>.<design key>, e.g. hx.sizes.3.L_m); values tables "
                         "{ lower, upper[, levels] } or { values = [...] } (docs/doe.md)"),
    "generator": Field(str, "full_factorial", choices=GENERATORS,
                       doc="how the points are made: every combination of the factors' "
                           "levels (om.FullFactorialGenerator), a Latin hypercube "
                           "(om.LatinHypercubeGenerator) or the rows of doe.points"),
    "levels": Field(int, 2, lo=2, hi=100,
                    doc="full factorial: levels of every lower/upper factor that gives none"),
    "samples": Field(int, 10, lo=1, hi=100000, doc="Latin hypercube: number of points"),
    "criterion": Field(str, "maximin", choices=LHS_CRITERIA,
                       doc="Latin hypercube: pyDOE's criterion (maximin: the most distant "
                           "points of 5 random hypercubes)"),
    "seed": Field(int, 0, lo=0, hi=2**32 - 1,
                  doc="random seed of the Latin hypercube and of the hold-out choice"),
    "points": Field(str, "", path=True,
                    doc="csv: the table of points, one column per factor named as in "
                        "doe.factors, one row per point"),
    "responses": Field(list, list(DEFAULT_RESPONSES), item=str,
                       doc="what is collected of each mission: dotted names of numbers of its "
                           "summary.json (fuel_total_kg, max_K.fuel_tank, "
                           "exergy_destroyed_GJ.total, hx.3.mass_kg, ...)"),
    "surrogate": Field(str, "kriging", choices=SURROGATES,
                       doc="the surrogate fitted to each response over the factors "
                           "(om.KrigingSurrogate, om.ResponseSurface) and checked on held-back "
                           "points"),
    "holdout": Field(float, 0.25, lo=0.0, hi=0.5,
                     doc="share of the successful points held back from the surrogate's "
                         "training and predicted to check it (R^2, RMS error); 0: trained on "
                         "every point, not checked"),
    "point_files": Field(str, "summary", choices=POINT_FILES,
                         doc="what each point's folder points/<index>/ holds: summary.json, "
                             "or everything `t2t run` writes (recorder, N2, plots, report: "
                             "about 5 MB and a few seconds a point)"),
    "max_points": Field(int, 1000, lo=1, hi=1000000,
                        doc="a design with more points is refused (a guard against a mistyped "
                            "full factorial)"),
}
