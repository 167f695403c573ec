"""The fault-injection campaign against the simulated Panda (``famhri faults``).

A case is one fault type injected at one moment of one plan on one seed
(:mod:`.cases`); :mod:`.run_case` runs it and keeps a :class:`~.record.CaseRecord`;
:mod:`.expectations` holds the expected outcome of every fault type as data and
:mod:`.judge` decides whether a record meets it; :mod:`.report` turns the records
into the per-fault table, its Markdown and the heat map.
"""
