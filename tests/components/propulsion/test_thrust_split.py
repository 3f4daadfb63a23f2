"""The installed thrust required, split equally over the engines."""

import numpy as np
from openmdao.utils.assert_utils import assert_check_partials

from t2t_mdao.components.propulsion.thrust_split import ThrustSplit

from helpers import component_problem


def test_each_engine_takes_an_equal_share_and_partials_match_complex_step():
    F = np.array([1.0e5, 1.6e5, 4.0e4])
    prob = component_problem(ThrustSplit(num_nodes=3, n_engines=4), thrust_required=F)
    # exact: a division by the engine count
    np.testing.assert_array_equal(prob.get_val("thrust_req", units="N"), F / 4)
    assert_check_partials(prob.check_partials(method="cs", out_stream=None), atol=1e-12,
                          rtol=1e-12)
