"""backsub: generated equations of motion for a rigid hub with dynamic effectors, solved by
back-substitution, on NumPy arrays.

    import numpy as np
    import backsub
    sc = backsub.load("scenarios/default.json")          # or backsub.from_dict({...})
    sc = backsub.Spacecraft(mass=750, r_BcB_B=[0, 0, 0], I_Bc_B=np.diag([900.0, 800, 600]),
                            omega_BN_B=[0, 0, 0.05])
    sc.add("hinged_rigid_body", mass=80, I_Sc_S=np.diag([60.0, 30, 30]), d=1.5, k=300, c=0,
           r_HB_B=[0, 1, 0.5], dcm_HB=np.eye(3), theta=0.1)
    xdot = sc.derivatives(sc.initial_state(), method="backsub")
    result = sc.simulate(duration=10, dt=0.01)            # GIL released while it runs
    result.to_pandas(); result.plot("run.png")

Parameter names are the scenario file's (docs/scenario-format.md, docs/effector-types.md); every type in
effector_types() is available to add(), which lists each field's shape, rule, meaning and units (as
hub_fields() does the hub's). Bad input raises InputError (a ValueError) whose message names the
field, as the command line's one line does.
"""

from ._control import LinearStateFeedback, MrpPd, mrp_difference
from ._core import InputError, diagnostic_names, methods
from ._linear import LinearModel
from ._result import Result
from ._spacecraft import Spacecraft, from_dict, load
from ._types import effector_types, hub_fields

__all__ = ["__version__", "InputError", "LinearModel", "LinearStateFeedback", "MrpPd", "Result", "Spacecraft",
           "diagnostic_names", "effector_types", "from_dict", "hub_fields", "load", "methods", "mrp_difference"]
from ._core import __version__  # CMakeLists.txt project(VERSION), through the C++ library
