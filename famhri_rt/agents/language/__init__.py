"""The embedded command grammar: lexicon, quantities, clauses, mentions, coreference, grounding and intents
by sentence embeddings, and the planner that compiles a reading into DSL steps."""
