"""Python side of hydro-pismc: the library that drives the FMUs, and the applications.

Library (import it; it imports nothing from ``hydro_pismc.apps``):

- ``hydro_pismc.fmu``: open an FMI 2.0 Co-Simulation FMU with fmpy, set and get by name;
- ``hydro_pismc.model_description``: a dependency-free reader of modelDescription.xml;
- ``hydro_pismc.cosim``: the closed loop of the plant and controller FMUs (Scenario, run,
  metrics, write_csv).

Applications (``hydro_pismc.apps``): the subcommands of the ``hydro-pismc`` command
(``hydro-pismc --help`` lists them), each also ``python -m hydro_pismc.apps.NAME``.
"""
