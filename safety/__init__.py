"""Safety: Panda limits, in-loop monitors, fault codes and the safe stop."""
