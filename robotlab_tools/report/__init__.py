"""The report's MATLAB listings (``listings/``) run in GNU Octave into the test fixtures
(``octave``)."""
