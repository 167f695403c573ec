"""The fault-injection campaign against the simulated Panda, and on the Franka (``famhri faults``).

A case is one fault type injected at one moment of one plan on one seed
(:mod:`.cases`); :mod:`.run_case` runs it and keeps a :class:`~.record.CaseRecord`;
:mod:`.expectations` holds the expected outcome of every fault type as data and
:mod:`.judge` decides whether a record meets it; :mod:`.report` turns the records
into the per-fault table, its Markdown and the heat map. :mod:`.run_case_franka`
runs the faults that act on the executor itself on an FR3 through libfranka
(``famhri faults --robot franka:HOST``; franka-sim on 127.0.0.1).
"""
