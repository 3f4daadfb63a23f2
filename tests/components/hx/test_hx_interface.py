"""Both mission exchanger models implement the one interface of ``components/hx/interface.py``."""

import inspect

import numpy as np
import pytest

from t2t_mdao.components.hx.interface import NODE_INPUTS, STATIC_INPUTS, HXModel
from t2t_mdao.components.hx.lumped import LumpedHX
from t2t_mdao.components.hx.transient import TransientOSFHX

MODELS = (TransientOSFHX, LumpedHX)
METHODS = ("state_info", "static_inputs", "steady_state")


@pytest.mark.parametrize("model", MODELS)
def test_a_model_implements_every_method_with_the_interface_signature(model):
    assert issubclass(model, HXModel)
    for name in METHODS:
        assert getattr(model, name) is not getattr(HXModel, name), f"{model.__name__}.{name}"
        assert (inspect.signature(getattr(model, name))
                == inspect.signature(getattr(HXModel, name))), f"{model.__name__}.{name}"


@pytest.mark.parametrize("model", MODELS)
def test_steady_states_have_the_declared_states(model):
    # the same call for both models: one operating point and two
    hx = model(num_nodes=1, fluids=("air", "pao"))
    states = hx.state_info()
    assert set(hx.static_inputs()) <= set(STATIC_INPUTS) | {"m_hx"}
    geometry = {k: np.array(v[2], dtype=float) for k, v in STATIC_INPUTS.items()}
    geometry["m_hx"] = np.array([30.0])
    T_in, mdot = np.array(NODE_INPUTS["T_in"][2]), np.array(NODE_INPUTS["mdot"][2])
    one = hx.steady_state(geometry, T_in, mdot, T0=288.15)
    two = hx.steady_state(geometry, np.stack([T_in, T_in + 5.0]), np.stack([mdot, mdot]))
    assert set(one) == set(states) == set(two)
    for name, info in states.items():
        assert np.shape(one[name]) == tuple(info["shape"]), name
        assert np.shape(two[name]) == (2,) + tuple(info["shape"]), name
        # every temperature between the two inlets (second law of a two-stream exchanger)
        assert np.all((one[name] > T_in[0]) & (one[name] < T_in[1])), name
