"""The synthetic user: head, speech, gaze, answers; the simulation FrameSource, Detector and Confirmer.

The user and its Aria recording (import the modules; nothing is re-exported here, so
importing the package stays light):

* :mod:`.user`: :class:`~.user.SyntheticUser`, :func:`~.user.make_user`, :func:`~.user.write_recording`;
  :mod:`.options`: :class:`~.options.UserOptions`, the recording's file names;
* :mod:`.head` (glasses frames, head pose, 1 kHz head motion), :mod:`.speech` (words with
  timestamps, misheard words), :mod:`.targets` (looks on the table frame, C2/C4 targets),
  :mod:`.gaze_timeline` (the gaze over a whole interaction), :mod:`.aria_writer` (MPS files);
* the one gaze model, shared with ``benchmarks/bench_gaze_filter.py``: :mod:`.gaze_patterns`
  (G1-G4), :mod:`.saccades` (eye movements), :mod:`.gaze_noise` (tracker error).
"""
