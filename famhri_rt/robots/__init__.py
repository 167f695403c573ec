"""Real robots and their test stand-ins: franka-sim (a MuJoCo FR3 that speaks
libfranka's protocol) and the plumbing that starts it and builds its model.

Kept free of imports: each module here is imported on its own, and two of them
(``franka_sim_model``, ``franka_sim_launch``) also run as plain scripts in
franka-sim's own venv.
"""
