"""The typed plan language of famhri-rt.

``famhri_rt.dsl`` holds everything a plan needs before anything moves: the scene
model (:mod:`.scene`), the primitives (:mod:`.primitives`), the tolerant parser
(:mod:`.parse`), the static verifier (:mod:`.verify`) and the linter CLI
(:mod:`.lint`). It imports nothing else of the project.
"""
