"""The kinematics core: what an arm is. Homogeneous transforms (``transforms``), DH tables
(``dh``), the serial arm and its forward kinematics, frames and Jacobian (``arm``), the classic
arms (``arms``), numeric poses (``poses``), the code generator that compiles sympy matrices into
numeric kernels (``codegen``), and what every entry point shares: input checks
(``validation``), exact numbers (``exact``), errors and print options. Imports nothing else of
robotlab."""
