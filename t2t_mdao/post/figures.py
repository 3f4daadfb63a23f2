"""matplotlib for the reports, on the Agg backend (files, no display).

The project's modules do not import pyplot themselves: each plot asks for it here, which
selects the backend first.
"""


def pyplot():
    """``matplotlib.pyplot`` on the Agg backend."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt
