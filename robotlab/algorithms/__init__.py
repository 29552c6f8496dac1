"""What is solved for an arm, each a function that takes one: inverse kinematics in closed form
(``ik``) and numerically (``dls``), statics (``statics``), joint trajectories (``trajectory``),
self-collision (``collision``), resolved-rate motion (``resolved_rate``), velocity and force
ellipses (``ellipses``). Uses only ``robotlab.core``."""
